# What the speech front ends say (chat --speech/--audio/--say, transcribe).
# Placeholders are in {braces}.
speech:
  not_caught: "Sorry, I did not catch that."
  unsure: "I am not sure I heard that right. Please say it again."
  unsure_heard: "heard \"{text}\" (not sure: confidence {confidence})"
  # After CONFIRM_AFTER_UNSURE unsure readings in a row (speech/defaults.py).
  confirm_heard: "Did you say \"{text}\"?"
  heard: "heard: {text}"
  listening: "Listening on the microphone: speak a request (Ctrl-C ends the chat)."
  building_lm: "Building the speech language model from the request generator (once, about a minute)..."
  no_speech_input: "No speech input: {reason}. The chat stays typed."
  no_voice: "No spoken replies: {reason}. Replies stay text."
  audio_file: "audio {file}"
  audio_error: "{reason}"
  acting: "Okay."

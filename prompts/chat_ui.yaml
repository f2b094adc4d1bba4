# What the terminal chat shows about itself beyond chat.yaml: the background model load,
# the scene picture and the live camera/video perception (dialog_agent/chat/loading.py,
# picture.py, live_perception.py). Placeholders are in {braces}.
chat_ui:
  loading_background: "Loading the NLU model in the background ({where}); look at the scene and type your first request meanwhile."
  prompt_loading: "(model loading) {prompt}"
  ready_background: "NLU model ready (loaded in {seconds} s)."
  waiting: "Waiting for the NLU model ({where}) to finish loading... {seconds} s"
  waiting_plain: "Waiting for the NLU model ({where}) to finish loading..."
  ready_after_wait: "NLU model ready (loaded in {seconds} s; this request waited {waited} s)."
  picture_path: "Scene picture with the ids and the pointing: {path} (/show opens it)"
  picture_inline: "(scene picture: {path})"
  picture_opened: "Opened the scene picture in the image viewer: {path}"
  picture_failed: "Cannot draw the scene picture ({error}); the chat goes on without it."
  live_source: "Perception: {source} (pointing is recognised in the video; /point and /scene are off)."
  live_holding: "pointing..."
  live_pointing: "pointing at: {candidates}"
  live_pointing_nothing: "pointing at: nothing (no object on the line)"
  live_no_person: "no person in view"
  live_no_pointing: "not pointing"
  live_ended: "(video ended)"
  live_ended_error: "(video stopped: {error})"
  live_no_command: "{command} is off while pointing comes from the video or camera."
  live_failed: "The video perception stopped ({error}); the chat goes on without it."

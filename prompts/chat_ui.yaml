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

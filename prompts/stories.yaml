# What `dialog-agent conversations export --stories` writes into a story file besides the
# turns (dialog_agent/stories/export.py). Placeholders are in {braces}.
stories:
  exported_description: "Conversation {cid} as it was held in a chat, exported from the store: every utterance and gesture with its time, and the reply the robot gave then."
  corrected_name: "conversation {cid}, corrected"
  corrected_description: "Conversation {cid} as it was held in `dialog-agent interactive`, up to the reply the user corrected; its last turn expects the corrected reply: {reply}"

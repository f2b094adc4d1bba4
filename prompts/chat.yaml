# What the terminal chat (`dialog-agent chat`) itself says: welcome, help, errors.
# The robot's replies come from prompts/responses.yaml and the dialog manager's prompts.
# Placeholders are in {braces}.
chat:
  welcome: "Talk to the robot. Type what you would say; /point IDS simulates a pointing gesture, /help lists the commands."
  loading_model: "Loading the NLU model ({where})..."
  loading_clip: "Loading the CLIP clarifier..."
  model_ready: "NLU model ready ({seconds} s)."
  model_failed: "The NLU model could not be loaded: {reason}"
  prompt: "you> "
  robot: "robot"
  bye: "Bye."
  help: |-
    Commands (everything else is said to the robot):
      /point ID [ID ...]   point at these objects (ids from the scene table), e.g. /point 2 5
      /point none          no pointing gesture (p = no)
      /point nothing       a pointing gesture that hits no object
      /scene FILE|NAME     load another scene: a scene JSON file or a demo scene name
                           ({demo_scenes})
      /show                show the scene picture with the ids and the pointing
      /state               show the conversation state (state, original query, cache, rounds)
      /reset               forget the conversation and start a new one
      /help                show this help
      /quit                leave the chat (Ctrl-D and Ctrl-C work too)
  unknown_command: "Unknown command {command}. Valid commands: {valid}."
  point_usage: "Usage: /point ID [ID ...] | /point none | /point nothing. Valid ids: {valid_ids}."
  bad_ids: "No object with id {bad} in this scene. Valid ids: {valid_ids}."
  scene_usage: "Usage: /scene FILE|NAME. Demo scenes: {demo_scenes}."
  correct_usage: "Usage: /correct API_CALL | REPLY: what the robot should have answered, e.g. /correct carry #cup or /correct Which cup do you mean?"
  interactive_help: "Interactive mode: after a robot reply, /correct API_CALL | REPLY says what it should have answered (e.g. /correct carry #cup). Corrections are saved in {folder}."
  nothing_to_correct: "There is no robot reply to correct yet."
  correction_failed: "The correction could not be saved: {reason}"
  correction_story: "Saved the corrected conversation as a story: {path}"
  correction_example: "Added a training example to {path}: {source} -> {meaning}"
  correction_no_nlu: "No NLU reading in that turn to learn from: only the story is saved."
  correction_no_example: "No meaning of the NLU's reading of \"{source}\" gives that reply: only the story is saved."
  correction_new_conversation: "The robot cannot act on a reply it did not give: continuing in a new conversation {cid} (same scene and gesture)."
  no_arguments: "{command} takes no arguments."
  scene_error: "Cannot load the scene: {reason}"
  empty_utterance: "Say something, or type /help."
  pointing_now: "Pointing at: {objects}"
  pointing_nothing: "Pointing gesture, but at no object (p = yes, no candidates)."
  pointing_none: "No pointing gesture (p = no)."
  reset_done: "Conversation reset: a new conversation {cid} starts (the last one stays as it was)."
  conversation: "Conversation {cid}."
  conversation_stored: "Conversation {cid}, saved in {store} after every turn."
  not_saved: "Not saved: {reason}. {count} turn(s) of conversation {cid} are in memory only; the next turn saves them if the store can be written again, and leaving the chat writes them to a file."
  not_saved_conflict: "Not saved: {reason}. Another chat is writing conversation {cid}: this chat's {count} unsaved turn(s) are written to a file when it ends; /reset goes on in a new conversation."
  saved_again: "Saved again: conversation {cid} is complete in {store}."
  unsaved_rescued: "{count} turn(s) of conversation {cid} could not be saved ({reason}); the whole conversation is written to {path}."
  unsaved_lost: "{count} turn(s) of conversation {cid} could not be saved ({reason}) nor written to a file ({error}): they are lost."
  invalid_utf8: "That line is not valid UTF-8 text (check the terminal's encoding); nothing was done."
  interrupted: "Interrupted: the last request was not finished."
  resumed: "Continuing conversation {cid} ({state}); the robot last said: {last}"
  resumed_other_scene: "Warning: conversation {cid} was held in scene {then}, and continues in {now}: its gestures and object ids belonged to the other scene."
  scene_loaded: "Scene {scene}: {count} objects."
  api_call: "API call"
  grounded: "grounded object"
  no_grounded: "no grounded object (the receiver finds the object itself)"
  second_grounded: "other object"
  state_title: "Conversation {cid}"
  warning: "warning: {message}"
  internal_error: "Something went wrong ({error}); the chat goes on. The traceback is in {log}."
  internal_error_no_log: "Something went wrong ({error}); the chat goes on. (No log file could be written.)"

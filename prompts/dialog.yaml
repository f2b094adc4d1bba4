# What the dialog manager itself says (the seven NLU responses live in responses.yaml),
# and the words it listens for when it asks for a confirmation.
# Placeholders: {object} the candidate as the robot describes it ("red cup", "apple"),
# {the_object} with "the" in front, {question} the last question asked.
dialog:
  # The NLU wrote something that breaks the target grammar: a safe, generic question.
  malformed_nlu: "Sorry, I did not understand that. Could you say it again in other words?"
  # The round limit was reached without an unambiguous API call.
  gave_up: "Sorry, I still cannot tell which object you mean. Let's start again: please point exactly to it and tell me what to do."
  # An empty utterance: nothing is sent to the NLU.
  empty_utterance: "I did not hear anything. What should I do?"
  # The clarifier found no candidate that fits the clarification: the cache stays as it was.
  clarifier_kept_none: "None of the objects you point at fits that. {question}"
  # Confirmation mode (pick-and-place literature): ask before a grounded call is executed.
  confirm_question: "Do you mean {the_object}?"
  confirm_unclear: "Please answer yes or no: do you mean {the_object}?"
  confirm_exhausted: "Then I do not know which object you mean. Please point exactly to it and tell me again."
  # While a question is open, an answer that is only one of these drops the request.
  cancelled: "OK, I forget that request. What should I do?"
  cancel_words: ["cancel", "cancel that", "never mind", "nevermind", "never mind that", "forget it", "forget that", "forget about it", "stop", "abort"]
  # The words (first word of the answer, or the whole answer) that mean yes or no.
  yes_words: ["yes", "yeah", "yep", "yup", "y", "correct", "right", "exactly", "sure", "ok", "okay", "affirmative", "that one", "yes please"]
  no_words: ["no", "nope", "nah", "n", "wrong", "not that one", "no way", "negative", "incorrect"]
  # Out of scope (dialog_agent/dialog/scope.py): no request in the utterance, so no API call.
  out_of_scope: "I can only do things with the objects around us. Tell me what to do, for example \"bring me that cup\", and point at the object."
  out_of_scope_question: "I cannot answer questions, but I can handle the objects around us. Tell me what to do, for example \"bring me that cup\", and point at the object."
  # A bare statement of a need: a suggestion. Keys are words of the statement.
  needs:
    thirsty: "Shall I bring you something to drink? Point at it and say \"bring me that\"."
    hungry: "Shall I bring you something to eat? Point at it and say \"bring me that\"."
    starving: "Shall I bring you something to eat? Point at it and say \"bring me that\"."
  # Small talk (the phrases are in dialog_agent/data/utterance_parts.yaml): a short reply,
  # no state change; while a question is open it is asked again after the reply.
  social:
    thanks: "You're welcome."
    greeting: "Hello! What can I do for you?"
    praise: "Thank you!"
    farewell: "Goodbye!"
  social_then_question: "{reply} {question}"
  # A part of a coordinated request stopped (gave up, not understood): what is not done.
  # {said} what the robot said about the part, {parts} the parts still to do, quoted.
  parts_dropped: "{said} I did not do the rest of the request: {parts}. Please ask for it again."
  # A new request while a question is open: the question is dropped (said before the reply).
  question_dropped: "OK, I drop my question."
  # A request that refers to an object by pointing ("bring me that") without a gesture.
  point_please: "I do not see you pointing. Please point exactly to the object you refer to."
  # A hint that only describes ("green") named in a response: "the green one", not "the green".
  attribute_as_noun: "{attribute} one"
  # The object the user names is in the scene, but not where they point ({seen}: "an apple").
  seen_elsewhere: "I see {seen}, but not where you point. Please point exactly to the {X}."
  # "never mind" when no question is open.
  nothing_to_cancel: "All right, nothing to do then. Tell me when you need something."
  # A correction after a call ("no, the other one"): these words (or a no-word first) mean
  # the user wants another of the objects pointed at, with the same action.
  correction_words: ["other", "another", "wrong", "different"]
  correction_none: "I see no other object there than {the_object}. Please point exactly to the one you mean."
  # An answer narrowed the candidates to several: the next question names what is left.
  # {kind} is what they share ("white bowl", or "one"), {options} how they differ.
  narrowed_question: "Which {kind} do you mean: {options}?"
  narrowed_option: "the {option}"
  narrowed_or: " or "
  narrowed_kind_any: "one"
  # How candidates that look alike are told apart, by position from left to right.
  positions: {2: ["left one", "right one"], 3: ["left one", "middle one", "right one"]}
  ordinal_position: "{ordinal} one from the left"
  ordinals: ["first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth"]
  # A pointing gesture that is no answer to the open question (chat /point), with the real time.
  gesture_late: "(That gesture came {elapsed} s after the question, after the {window} s window: it is no answer. The robot now sees it and still waits for your answer.)"
  gesture_same: "(You still point at the same objects: that is no new answer. The robot still waits for your answer.)"
  gesture_none: "(No pointing gesture now: that is no answer. The robot still waits for your answer.)"

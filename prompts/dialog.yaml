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
  cancel_words: ["cancel", "never mind", "nevermind", "forget it", "forget about it", "stop", "abort"]
  # The words (first word of the answer, or the whole answer) that mean yes or no.
  yes_words: ["yes", "yeah", "yep", "yup", "y", "correct", "right", "exactly", "sure", "ok", "okay", "affirmative", "that one", "yes please"]
  no_words: ["no", "nope", "nah", "n", "wrong", "not that one", "no way", "negative", "incorrect"]

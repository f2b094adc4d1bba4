"""Request evidence (dialog_agent/dialog/scope.py): what reaches the NLU and what does not."""
import pytest

from dialog_agent.dialog.scope import Scope, classify

REQUESTS = ["bring me that", "could you hand me the cup?", "please wash this bowl",
            "I need the knife", "can I have that one", "that one please", "okay now discard the peel",
            "would you be so kind as to soap the fork", "turn-on the kettle",
            "grabbing the bottle", "put this apple in the bowl", "cut this orange for me"]
QUESTIONS = ["what's the weather", "how are you", "what is this?", "who are you", "is it raining"]
STATEMENTS = ["I'm thirsty", "hello", "thanks", "good morning", "I am tired", "🍎🍎", "",
              "asdf qwer", "12345", "the weather is nice", "I want to sleep", "no", "yes"]


@pytest.mark.parametrize("text", REQUESTS)
def test_requests_have_evidence(text):
    assert classify(text) is Scope.REQUEST


@pytest.mark.parametrize("text", QUESTIONS)
def test_questions_are_questions(text):
    assert classify(text) is Scope.QUESTION


@pytest.mark.parametrize("text", STATEMENTS)
def test_statements_chit_chat_and_junk_are_no_requests(text):
    assert classify(text) is Scope.STATEMENT

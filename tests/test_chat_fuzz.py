"""Seeded fuzz of the chat (tools/fuzz/chat.py): hostile commands and utterances never
raise, never print "Something went wrong" and never print a control character."""
from tools.fuzz.chat import fuzz


def test_fuzzed_chat_input_has_no_findings(tmp_path):
    report = fuzz(1000, seed=14, folder=tmp_path)
    assert report.commands > 400 and report.utterances > 300
    assert report.findings == [], "\n".join(report.findings[:5])

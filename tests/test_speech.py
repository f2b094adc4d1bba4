"""Speech in and out without a sound card: WAVs of any format are read and converted, a bad
one is one line; requests spoken by espeak-ng are transcribed with a domain model built from
the generator; the microphone path runs on a fake stream; missing PortAudio is one line."""
import struct

import numpy as np
import pytest

from dialog_agent.dialog.utterance_parts import social_kind
from dialog_agent.dialog.utterances import is_correction
from dialog_agent.speech import mic
from dialog_agent.speech.answers import correction_lines, small_talk_lines
from dialog_agent.speech.audio import RATE, Audio, decode_wav, encode_wav, read_wav, resample
from dialog_agent.speech.domain_lm import TURN_WEIGHT, build_corpus, model_paths, read_cmu, words_of
from dialog_agent.speech.errors import SpeechError, SpeechUnavailable
from dialog_agent.speech.pronounce import ESPEAK_TO_CMU, pronounce
from dialog_agent.speech.wer import WordErrors, edit_distance
from speech_support import FakeStream, recognizer, small_model, small_models, spoken, write_spoken

CMU_PHONES = {p for phones in ESPEAK_TO_CMU.values() for p in phones.split()}


def _wav(tag: int, channels: int, rate: int, bits: int, payload: bytes, extensible=False) -> bytes:
    fmt = struct.pack("<HHIIHH", 0xFFFE if extensible else tag, channels, rate,
                      rate * channels * bits // 8, channels * bits // 8, bits)
    if extensible:
        fmt += struct.pack("<HHI", 22, bits, 0) + struct.pack("<H", tag) + b"\0" * 14
    chunks = b"fmt " + struct.pack("<I", len(fmt)) + fmt + b"data" + struct.pack("<I", len(payload)) + payload
    return b"RIFF" + struct.pack("<I", 4 + len(chunks)) + b"WAVE" + chunks


def test_any_pcm_or_float_wav_becomes_16khz_mono():
    tone = 0.5 * np.sin(2 * np.pi * 440 * np.arange(44100) / 44100)  # 1 s at 44.1 kHz
    stereo16 = np.repeat((tone * 32767).astype("<i2"), 2).tobytes()
    as_float = tone.astype("<f4").tobytes()
    as_8bit = ((tone * 127) + 128).astype(np.uint8).tobytes()
    v24 = (tone * (2 ** 23 - 1)).astype(np.int32)
    as_24bit = np.stack([v24 & 255, (v24 >> 8) & 255, (v24 >> 16) & 255], 1).astype(np.uint8).tobytes()
    for data in (_wav(1, 2, 44100, 16, stereo16), _wav(3, 1, 44100, 32, as_float),
                 _wav(1, 1, 44100, 8, as_8bit), _wav(1, 1, 44100, 24, as_24bit),
                 _wav(1, 2, 44100, 16, stereo16, extensible=True)):
        audio = decode_wav(data)
        assert audio.rate == RATE and abs(len(audio.samples) - RATE) <= 1
        assert 0.3 < float(np.sqrt(np.mean(audio.samples ** 2))) < 0.4  # a 0.5 sine: 0.354


def test_bad_wavs_are_one_line_naming_the_file(tmp_path):
    cases = {"noise.wav": b"\x00\x01" * 50, "empty.wav": b"",
             "alaw.wav": _wav(6, 1, 8000, 8, b"\0" * 100),
             "nodata.wav": _wav(1, 1, 8000, 16, b"")[:-8]}
    for name, data in cases.items():
        (tmp_path / name).write_bytes(data)
        with pytest.raises(SpeechError) as raised:
            read_wav(tmp_path / name)
        assert str(tmp_path / name) in str(raised.value) and "\n" not in str(raised.value)
    with pytest.raises(SpeechError, match="No such file"):
        read_wav(tmp_path / "missing.wav")
    with pytest.raises(SpeechError, match="directory"):
        read_wav(tmp_path)


def test_written_wav_reads_back_and_resampling_keeps_duration():
    audio = Audio(np.linspace(-0.5, 0.5, 22050, dtype=np.float32), 22050)
    back = decode_wav(encode_wav(audio))
    assert back.rate == RATE and abs(back.seconds - 1.0) < 1e-3
    assert len(resample(np.zeros(8000, np.float32), 8000)) == RATE


def test_missing_words_get_cmu_phones_from_espeak():
    for word in ("courgette", "ramekin", "zxqlamp"):
        phones = pronounce(word).split()
        assert phones and set(phones) <= CMU_PHONES, (word, phones)
    assert pronounce("cup") == "K AH P"


def test_corpus_keeps_real_words_and_drops_typos():
    cmu = {w: ["X"] for w in ("bring", "me", "the", "please")}
    lines = build_corpus(["Bring me the courgette, please!", "brnig me the cup"], cmu, {"courgette"})
    assert lines[0] == "bring me the courgette please"
    assert not any("brnig" in line for line in lines)
    assert "the green one" in lines and "teddy bear" in lines  # answers and every COCO label


def test_corpus_has_the_small_talk_and_corrections_the_dialog_acts_on():
    lines = build_corpus([], read_cmu(model_paths()[1]), set())
    assert lines.count("thank you") == TURN_WEIGHT and "thank you robot" in lines
    assert lines.count("no the other one") == TURN_WEIGHT and "the other cup" in lines
    assert "the other sceneobject" in lines  # "the other" + any object in view
    assert "thx" not in lines  # written, not said
    # each line is one the dialog reads as small talk, or as a correction after a call
    assert all(social_kind(line) is not None for line in small_talk_lines())
    assert all(is_correction(line) for line in correction_lines())


def test_domain_model_covers_requests_answers_and_labels():
    model = small_model()
    dictionary = read_cmu(model.dictionary)
    for word in ("bring", "green", "left", "toothbrush", "hair", "drier", "yes", "courgette"):
        assert word in dictionary, word
    assert model.arpa.read_text().startswith("Corpus:") or "\\data\\" in model.arpa.read_text()


@pytest.fixture(scope="module")
def asr():
    return recognizer()


@pytest.mark.parametrize("text", ["bring me that apple", "open the fridge please", "the green one"])
def test_spoken_requests_are_transcribed(asr, tmp_path, text):
    path = write_spoken(tmp_path / "request.wav", text)
    assert asr.transcribe(read_wav(path)).text == text


def test_requests_of_two_parts_are_heard_with_their_join(asr):
    asr.add_labels(["apple", "banana", "cup"])
    assert asr.transcribe(spoken("give me the apple and the banana")).text == "give me the apple and the banana"
    assert asr.transcribe(spoken("bring me the cup and then open the fridge")).text.endswith(
        " cup and then open the fridge")


@pytest.mark.parametrize("text", ["thank you", "good job", "no the other one", "the other cup"])
def test_small_talk_and_corrections_are_heard_with_no_question_open(asr, text):
    asr.add_labels(["cup", "cup", "bowl"])
    assert asr.transcribe(spoken(text)).text == text


def test_confidence_is_the_lowest_word_posterior_and_marks_unsure_words(tmp_path):
    rec = recognizer()
    audio = read_wav(write_spoken(tmp_path / "request.wav", "open the fridge please"))
    heard = rec.transcribe(audio)
    assert heard.text == "open the fridge please" and 0.0 < heard.confidence <= 1.0
    assert not heard.unsure  # clearly spoken words are acted on at the default minimum
    rec.min_confidence = min(1.0, heard.confidence + 1e-6)
    if heard.confidence < 1.0:
        again = rec.transcribe(audio)
        assert again.text == heard.text and again.unsure and again.confidence == heard.confidence
    rec.min_confidence = 0.0
    assert not rec.transcribe(audio).unsure
    silence = rec.transcribe(Audio(np.zeros(RATE, np.float32), RATE))
    assert not silence.heard and not silence.unsure  # nothing heard is not "unsure"
    with pytest.raises(ValueError, match="min_confidence"):
        type(rec)(small_model(), min_confidence=1.5)


def test_answers_are_heard_with_the_answer_model_while_a_question_is_open():
    rec = recognizer(answers=True)
    rec.add_labels(["cup", "cup", "bowl"])
    for answer in ("no", "nope"):  # as a request: "bowl", "no the"
        audio = spoken(answer)
        assert rec.transcribe(audio).text != answer
        assert rec.transcribe(audio, answering=True).text == answer
    cancel = spoken("cancel")  # said with nothing open too ("nothing to cancel"): both hear it
    assert rec.transcribe(cancel).text == rec.transcribe(cancel, answering=True).text == "cancel"
    request = spoken("bring me that cup")  # a new request while a question is open
    assert rec.transcribe(request, answering=True).text == "bring me that cup"
    switch = spoken("actually open the fridge")  # how a new request often starts then
    assert rec.transcribe(switch, answering=True).text == "actually open the fridge"
    assert rec.transcribe(request).text == "bring me that cup"  # and back to the request model


def test_silence_and_faint_noise_are_heard_as_nothing(asr):
    quiet = np.random.default_rng(1).normal(0, 2e-4, RATE).astype(np.float32)
    for audio in (Audio(np.zeros(RATE, np.float32), RATE), Audio(quiet, RATE), Audio(np.zeros(0, np.float32), RATE)):
        transcript = asr.transcribe(audio)
        assert transcript.text == "" and not transcript.heard


def test_labels_the_perception_reports_become_words(asr):
    assert not asr.knows("zxqlamp")
    assert asr.add_labels(["zxqlamp", "cup"]) == ["zxqlamp"]
    assert asr.knows("zxqlamp") and asr.add_labels(["zxqlamp"]) == []


def test_microphone_stream_is_cut_into_utterances(asr):
    stream = FakeStream(0.5, spoken("bring me that apple"), 1.2, spoken("the green one"), 0.8)
    heard = [asr.transcribe(audio).text for audio in mic.utterances(stream)]
    assert heard == ["bring me that apple", "the green one"]


def test_no_portaudio_is_one_line(monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_portaudio(name, *args, **kwargs):
        if name == "sounddevice":
            raise OSError("PortAudio library not found")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_portaudio)
    with pytest.raises(SpeechUnavailable) as raised:
        mic.Microphone()
    assert "PortAudio" in str(raised.value) and "\n" not in str(raised.value)


def test_word_error_rate_counts_edits_over_reference_words():
    assert edit_distance("bring me that cup".split(), "bring me the cup please".split()) == 2
    errors = WordErrors()
    errors.add(words_of("Bring me that cup!"), ["bring", "me", "that", "cup"])
    errors.add(["yes"], [])
    assert (errors.edits, errors.words, errors.rate) == (1, 5, 0.2)


def test_noise_is_added_at_the_asked_snr():
    from dialog_agent.bench.speech import add_noise

    speech = spoken("bring me that apple").samples
    noisy = add_noise(speech, 10.0, np.random.default_rng(0))
    loud = np.abs(speech) > 10 ** (-50 / 20)
    snr = 10 * np.log10(np.mean(speech[loud] ** 2) / np.mean((noisy - speech) ** 2))
    assert abs(snr - 10.0) < 0.5


def test_bench_speech_hears_and_reads_with_the_domain_asked_for(tmp_path, monkeypatch, capsys):
    import json

    from cli.main import main
    from dialog_agent.speech import asr as asr_module

    monkeypatch.setattr(asr_module, "domain_models", small_models)
    code = main(["bench", "speech", "--domain", "workbench", "--limit", "1",
                 "--voices", "en-us+klatt3", "--speeds", "180"])
    out, _ = capsys.readouterr()
    assert code == 0 and "speech benchmark (workbench): 1 requests of" in out
    assert "workbench_requests.jsonl" in out  # the workbench's own hand-written set
    requests = tmp_path / "charge.jsonl"  # a verb only the workbench has
    requests.write_text("".join(json.dumps({"source": source, "target": target}) + "\n" for source, target in
                                [("yes | drill | charge this drill", "charge #drill"),
                                 ("no |  | charge the battery", "charge battery")]), encoding="utf-8")
    assert main(["bench", "speech", "--domain", "workbench", "--data", str(requests),
                 "--voices", "en-us+klatt3", "--speeds", "180"]) == 0
    header, _, *rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith("|")]
    assert header.split("|")[-3:-1] == [" acts wrong % ", " asks again % "]
    clean = rows[1].split("|")  # the "all" row of the clean speech
    assert clean[1].strip() == "**clean**" and float(clean[8]) == 100.0  # typed: the workbench model
    assert float(clean[7]) > 0  # heard, and compared in the workbench's verbs, not the kitchen's
    assert main(["bench", "speech", "--answers", "--limit", "3", "--voices", "en-us+klatt"]) == 0
    rows = [line.split("|") for line in capsys.readouterr().out.splitlines() if line.startswith("| ")]
    answers, turns = rows[2:4], rows[6:8]  # each table: a header, its rule, one row per model
    assert "answers" in rows[0][2] and "turns without a request" in rows[4][2]
    assert [row[1].strip() for row in answers + turns] == ["request model", "answer model"] * 2
    assert all(row[2].strip() == "3" for row in answers + turns)  # yes, yeah, yep; 3 small talk
    assert main(["bench", "speech", "--answers", "--question-open"]) == 2
    assert "--answers speaks the answers" in capsys.readouterr().err
    assert main(["bench", "speech", "--domain", "nope"]) == 2
    assert "--domain nope" in capsys.readouterr().err


def test_speak_then_transcribe_on_the_command_line(tmp_path, monkeypatch, capsys):
    from cli.main import main
    from dialog_agent.speech import asr as asr_module

    monkeypatch.setattr(asr_module, "domain_models", small_models)
    wav = tmp_path / "request.wav"
    assert main(["speak", "please bring me that apple", "--out", str(wav)]) == 0
    (tmp_path / "bad.wav").write_text("hello")
    code = main(["transcribe", str(wav), str(tmp_path / "bad.wav"), str(wav)])
    out, err = capsys.readouterr()
    assert code == 1 and out.splitlines() == ["please bring me that apple"] * 2
    assert err.strip() == f"dialog-agent transcribe: error: {tmp_path / 'bad.wav'}: not a WAV file (no RIFF/WAVE header)"
    answer = tmp_path / "cancel.wav"
    assert main(["speak", "cancel", "--out", str(answer)]) == 0
    capsys.readouterr()
    assert main(["transcribe", str(answer), "--answer"]) == 0  # as the answer to a question
    assert capsys.readouterr().out.splitlines() == ["cancel"]
    assert main(["transcribe", str(wav), "--min-confidence", "1.0"]) == 0  # heard, but not sure
    out, err = capsys.readouterr()
    assert out.splitlines() == ["please bring me that apple"] and "not sure: confidence" in err
    with pytest.raises(SystemExit) as exit_code:
        main(["transcribe", str(wav), "--min-confidence", "2"])
    assert exit_code.value.code == 2 and "--min-confidence: expected a number in 0..1" in capsys.readouterr().err
    assert main(["speak", "hello", "--out", str(wav), "--voice", "xx-nope"]) == 2
    assert capsys.readouterr().err.strip() == ("dialog-agent speak: error: no espeak-ng voice 'xx-nope' "
                                               "(try en-us, en-us+klatt, en)")

"""The MiniLM NLU: the pretrained encoder (frozen) + a small pointer decoder (`pointer.py`).

A model directory holds

    model_card.json        kind `dialog-agent-minilm-nlu`, how it was trained, its metrics
    config.json            the PointerConfig (decoder shape, verb ids, encoder layers used)
    decoder.safetensors    the decoder weights (the encoder comes from the pinned wheel)

At run time a request is tokenized by MiniLM's WordPiece, encoded once, then decoded by a
span-constrained beam search: the first token is a verb, an argument starts at a word of
the utterance and continues with the next piece or ends at a word end, `#` at most once,
at most two arguments, never the same span twice. Hypotheses are rendered as meaning
strings and picked exactly as for the T5 NLU (grammar, `decide`, fit checks, mending).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Sequence

import torch

from dialog_agent.nlu.beam import NEG_INF, Hypothesis, ScoredText, next_beams
from dialog_agent.nlu.casing import as_written
from dialog_agent.nlu.checkpoint import CheckpointError
from dialog_agent.nlu.minilm import MiniLmEncoder
from dialog_agent.nlu.pointer import COMMA, END, HASH, SPECIAL, START, PointerConfig, PointerDecoder
from dialog_agent.nlu.t5 import T5NLU, ranking_options
from dialog_agent.nlu_io import ApiCall

CARD_KIND = "dialog-agent-minilm-nlu"
# How far the fit checks may overrule the pointer decoder (`fit_margin`, `mend_phrases` of a
# card; see `T5NLU._render`). It copies whole spans of what was said, so growing an argument
# to the "whole phrase" only adds adjunct words ("the tray real" of "the tray real quick"),
# and a lower hypothesis should win only where the model is unsure: picked on generated
# validation and benchmarks/human_requests.jsonl (docs/nlu.md).
POINTER_RANKING = (1.0, False)
CARD_FILE = "model_card.json"
CONFIG_FILE = "config.json"
WEIGHTS_FILE = "decoder.safetensors"


@dataclass(frozen=True)
class PieceView:
    """The utterance pieces of one encoded row: char spans into the lower-cased utterance."""

    text: str  # the lower-cased utterance
    spans: list[tuple[int, int]]  # per row position; (-1, -1) outside the utterance
    word_starts: list[bool]
    original: str = ""  # the utterance as written (for the capitals of names); "" = `text`

    def is_piece(self, j: int) -> bool:
        return 0 <= j < len(self.spans) and self.spans[j][0] >= 0

    def ends_word(self, j: int) -> bool:
        return not self.is_piece(j + 1) or self.word_starts[j + 1]

    def starts(self) -> list[int]:
        """Positions where an argument may start: a word start with a letter or digit."""
        return [j for j, (s, e) in enumerate(self.spans)
                if s >= 0 and self.word_starts[j] and any(ch.isalnum() for ch in self.text[s:e])]

    def span_text(self, first: int, last: int) -> str:
        return self.text[self.spans[first][0] : self.spans[last][1]]

    def written(self, first: int, last: int) -> str:
        """The span as the user wrote it: a name keeps its capitals (`casing.as_written`)."""
        start = self.spans[first][0]
        return as_written(self.span_text(first, last), self.original, start) if self.original else \
            self.span_text(first, last)


def meaning_tokens(call: ApiCall, view: PieceView, verbs: dict[str, int], fixed: int) -> list[int] | None:
    """[START, verb, ..., END] for a meaning, or None when an argument is no span of pieces."""
    tokens = [START, verbs[call.verb]] if call.verb in verbs else None
    if tokens is None:
        return None
    begins = {s: j for j, (s, e) in enumerate(view.spans) if s >= 0}
    ends = {e: j for j, (s, e) in enumerate(view.spans) if s >= 0}
    for n, arg in enumerate(call.args):
        if n:
            tokens.append(COMMA)
        if arg.startswith("#"):
            tokens.append(HASH)
            arg = arg[1:]
        if not arg:
            continue
        arg = arg.lower()  # the user's capitals ("Maria") are restored from the text, not learned
        at = view.text.find(arg)
        while at >= 0 and not (at in begins and at + len(arg) in ends):
            at = view.text.find(arg, at + 1)
        if at < 0:
            return None
        tokens.extend(fixed + j for j in range(begins[at], ends[at + len(arg)] + 1))
    tokens.append(END)
    return tokens


def render(tokens: Sequence[int], view: PieceView, verbs: list[str], fixed: int) -> str:
    """Output ids (after START) -> a meaning string like `pour milk, #bowl` ("" if no verb)."""
    if not tokens or not SPECIAL <= tokens[0] < fixed:
        return ""
    args: list[str] = []
    current: list[int] = []
    hashed = False

    def close() -> None:
        text = view.written(current[0], current[-1]) if current else ""
        args.append(("#" if hashed else "") + text)

    for token in tokens[1:]:
        if token == END:
            break
        if token == HASH:
            hashed = True
        elif token == COMMA:
            close()
            current, hashed = [], False
        elif token >= fixed:
            current.append(token - fixed)
    if current or hashed:
        close()
    return f"{verbs[tokens[0] - SPECIAL]} {', '.join(args)}".strip()


class SpanRule:
    """Allowed next output ids for one utterance, given what was written (see module doc)."""

    def __init__(self, view: PieceView, fixed: int, verb_count: int) -> None:
        self.view = view
        self.fixed = fixed
        self.verbs = list(range(SPECIAL, SPECIAL + verb_count))
        self.starts = [fixed + j for j in view.starts()]

    def allowed(self, written: list[int]) -> list[int]:
        if not written:
            return self.verbs
        args_done, hash_used, current, current_hash, first = 0, False, [], False, None
        for token in written[1:]:
            if token == HASH:
                hash_used = current_hash = True
            elif token == COMMA:
                first = (current_hash, tuple(current))
                args_done, current, current_hash = args_done + 1, [], False
            else:
                current.append(token - self.fixed)
        ids: list[int] = []
        if not current and not current_hash:  # an argument starts
            ids.extend(self.starts)
            if not hash_used:
                ids.append(HASH)
            return ids
        can_end = not current  # a bare '#'
        if current:
            last = current[-1]
            if self.view.is_piece(last + 1):
                ids.append(self.fixed + last + 1)
            can_end = self.view.ends_word(last)
            if first is not None and first[1] and self.view.span_text(first[1][0], first[1][-1]) == \
                    self.view.span_text(current[0], last):
                can_end = False  # "carry stove, stove": never an intended call
        else:
            ids.extend(self.starts)
        if can_end:
            ids.append(END)
            if args_done == 0:
                ids.append(COMMA)
        return ids


def beam_search(decoder: PointerDecoder, features: torch.Tensor, mask: torch.Tensor, rules: list[SpanRule],
                num_beams: int = 4, length_penalty: float = 1.0) -> list[list[Hypothesis]]:
    """Per row, up to `num_beams` finished hypotheses (output ids after START, ending with
    END), best first."""
    k = max(1, num_beams)
    batch = features.shape[0]
    copyable = torch.zeros(mask.shape, dtype=torch.bool)
    for row, rule in enumerate(rules):
        for j in range(min(len(rule.view.spans), mask.shape[1])):
            copyable[row, j] = rule.view.is_piece(j)
    state = decoder.expand(decoder.encode(features, mask, copyable), k)
    width = decoder.config.fixed + features.shape[1]
    caches = [[] for _ in decoder.blocks]
    tokens = torch.full((batch * k,), START, dtype=torch.long)
    scores = torch.full((batch, k), NEG_INF)
    scores[:, 0] = 0.0
    histories: list[list[int]] = [[] for _ in range(batch * k)]
    finished: list[list[Hypothesis]] = [[] for _ in range(batch)]
    open_rows = [True] * batch
    for position in range(decoder.config.max_length):
        logp = decoder.step(tokens, position, state, caches)
        allowed = torch.full((batch * k, width), NEG_INF)
        live = scores.view(-1).tolist()
        for row in range(batch * k):
            if open_rows[row // k] and live[row] > NEG_INF:  # dead beams hold filler tokens
                allowed[row, rules[row // k].allowed(histories[row])] = 0.0
        total = (scores.view(-1, 1) + logp + allowed).view(batch, k * width)
        top_scores, top_index = total.topk(2 * k, dim=1)
        step = next_beams(top_scores.tolist(), top_index.tolist(), width, k, END, END, open_rows)
        for b, row, score in step.ended:
            finished[b].append(Hypothesis(histories[row] + [END], score / (position + 1) ** length_penalty))
        for b in range(batch):
            if len(finished[b]) >= k:
                open_rows[b] = False
        if not any(open_rows):
            break
        index = torch.tensor(step.rows)
        tokens = torch.tensor(step.tokens)
        scores = torch.tensor(step.scores).view(batch, k)
        histories = [histories[r] + [t] for r, t in zip(step.rows, step.tokens)]
        for cache in caches:
            cache[:] = [c.index_select(0, index) for c in cache]
    return [sorted(row, key=lambda h: h.score, reverse=True)[:k] for row in finished]


class MiniLmNLU(T5NLU):
    """MiniLM encoder + pointer decoder behind the T5 NLU's interface and rendering."""

    def __init__(self, encoder: MiniLmEncoder, decoder: PointerDecoder, card: dict, *,
                 fit_checks: bool | None = None, length_penalty: float | None = None) -> None:
        self.encoder = encoder
        self.decoder = decoder.eval()
        self.card = card
        self.target_field = "meaning"
        self.model_input = "no-labels"
        self.length_penalty = float(card.get("length_penalty", 1.0) if length_penalty is None else length_penalty)
        self.fit_checks = True if fit_checks is None else fit_checks
        self.fit_margin, self.mend_phrases = ranking_options(card, *POINTER_RANKING)
        self.tokenizer = encoder.tokenizer
        self.span_vocabulary = None

    def encode(self, flags: list[bool], utterances: list[str]) -> tuple[torch.Tensor, torch.Tensor, list[PieceView]]:
        """Encoder features (N, L, width), their mask (N, L) and the pieces of each utterance."""
        encoded = self.encoder.tokenize(flags, utterances)
        views = [PieceView(u.lower(), s, w, u) for u, s, w in zip(utterances, encoded.utterance_spans, encoded.word_starts)]
        return self.encoder.features(encoded), encoded.attention_mask.bool(), views

    @torch.inference_mode()
    def _search(self, normalized: Sequence[str], num_beams: int, batch_size: int,
                utterances: Sequence[str] | None = None) -> tuple[list[int], list[list[Hypothesis]], list[PieceView]]:
        """Per source: the WordPiece pieces the encoder read ([CLS] flag [SEP] utterance [SEP]),
        its beam hypotheses (best first, their output ids each ending with END) and its pieces."""
        config = self.decoder.config
        flags = [text.startswith("yes") for text in normalized]
        if utterances is None:
            utterances = [text.split("|", 1)[1].strip() for text in normalized]
        order = sorted(range(len(flags)), key=lambda i: len(utterances[i]))
        lengths = [0] * len(flags)
        beams: list[list[Hypothesis]] = [[] for _ in flags]
        views: list[PieceView | None] = [None] * len(flags)
        for start in range(0, len(order), batch_size):
            chunk = order[start : start + batch_size]
            features, mask, chunk_views = self.encode([flags[i] for i in chunk], [utterances[i] for i in chunk])
            rules = [SpanRule(view, config.fixed, len(config.verbs)) for view in chunk_views]
            hyps = beam_search(self.decoder, features, mask, rules, num_beams=num_beams,
                               length_penalty=self.length_penalty)
            for row, i in enumerate(chunk):
                lengths[i], beams[i], views[i] = int(mask[row].sum()), hyps[row], chunk_views[row]
        return lengths, beams, views

    def _beams(self, normalized: Sequence[str], num_beams: int, batch_size: int,
               utterances: Sequence[str] | None = None) -> tuple[list[int], list[list[Hypothesis]]]:
        lengths, beams, _ = self._search(normalized, num_beams, batch_size, utterances)
        return lengths, beams

    def _hypotheses(self, normalized: Sequence[str], num_beams: int, batch_size: int,
                    utterances: Sequence[str] | None = None) -> list[list[ScoredText]]:
        config = self.decoder.config
        _, beams, views = self._search(normalized, num_beams, batch_size, utterances)
        return [[ScoredText(render(h.tokens, view, config.verbs, config.fixed), h.score) for h in row]
                for row, view in zip(beams, views)]

    def parameter_count(self) -> int:
        """Weights run per request: the frozen encoder's and the decoder's."""
        return sum(p.numel() for p in self.encoder.model.parameters()) + \
            sum(p.numel() for p in self.decoder.parameters())


def save_model(decoder: PointerDecoder, card: dict, out_dir: Path) -> None:
    """Write the three files (weights last, via a temporary name)."""
    from safetensors.torch import save_file

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / CONFIG_FILE).write_text(json.dumps(decoder.config.to_dict(), indent=2) + "\n", encoding="utf-8")
    card = {"kind": CARD_KIND, **card}
    (out_dir / CARD_FILE).write_text(json.dumps(card, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    state = {k: v.detach().to(torch.float16).contiguous().clone() for k, v in decoder.state_dict().items()}
    tmp = out_dir / (WEIGHTS_FILE + ".tmp")
    save_file(state, str(tmp), metadata={"format": "pt"})
    tmp.replace(out_dir / WEIGHTS_FILE)


def is_minilm_dir(model_dir: Path) -> bool:
    """True when `model_dir` holds a card of this kind (so `load_nlu` can pick the loader)."""
    try:
        card = json.loads((Path(model_dir) / CARD_FILE).read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError, UnicodeDecodeError):
        return False
    return isinstance(card, dict) and card.get("kind") == CARD_KIND


def load_decoder(model_dir: Path) -> tuple[PointerDecoder, dict]:
    """The decoder (fp32) and card of a model directory (raises CheckpointError)."""
    from safetensors import SafetensorError
    from safetensors.torch import load_file

    model_dir = Path(model_dir)
    for name in (CARD_FILE, CONFIG_FILE, WEIGHTS_FILE):
        if not (model_dir / name).is_file():
            raise CheckpointError(f"{model_dir} lacks {name}: incomplete MiniLM NLU directory")
    try:
        card = json.loads((model_dir / CARD_FILE).read_text(encoding="utf-8"))
        raw = json.loads((model_dir / CONFIG_FILE).read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise CheckpointError(f"{model_dir}: card or config is not valid JSON ({error})") from None
    if card.get("kind") != CARD_KIND:
        raise CheckpointError(f"{model_dir / CARD_FILE}: kind is {card.get('kind')!r}, expected {CARD_KIND!r}")
    try:
        config = PointerConfig(**raw)
    except TypeError as error:
        raise CheckpointError(f"{model_dir / CONFIG_FILE}: not a pointer decoder config ({error})") from None
    decoder = PointerDecoder(config)
    try:
        state = load_file(str(model_dir / WEIGHTS_FILE))
    except (SafetensorError, OSError) as error:
        raise CheckpointError(f"{model_dir / WEIGHTS_FILE}: unreadable safetensors ({error})") from None
    try:
        decoder.load_state_dict({k: v.float() for k, v in state.items()})
    except RuntimeError as error:
        raise CheckpointError(f"{model_dir / WEIGHTS_FILE}: weights do not fit {CONFIG_FILE} ({str(error)[:120]})") from None
    return decoder.eval(), card


def load_minilm_nlu(model_dir: Path, encoder: MiniLmEncoder | None = None) -> MiniLmNLU:
    """A MiniLM NLU directory plus the verified encoder of the pinned wheel."""
    from dialog_agent.nlu.minilm import EncoderError

    decoder, card = load_decoder(model_dir)
    layers = tuple(card.get("encoder_layers", (-1,)))
    if encoder is None:
        try:
            encoder = MiniLmEncoder.from_files(layers=layers)
        except EncoderError as error:
            raise CheckpointError(str(error)) from None
    return MiniLmNLU(encoder, decoder, card)

"""Greedy and beam decoding for a small T5 without `generate`'s per-step overhead.

At a few million parameters the cost of HF `generate` is its Python machinery (logits
processors, cache objects, mask building), not arithmetic: 70 ms for a 10-token beam search
where the matrix products need a few. This module runs the encoder once with plain tensor
ops (HF's encoder forward spends 40% of its time on bookkeeping at this size), precomputes the
cross-attention keys/values of every decoder layer, and then runs the decoder one token at a
time on a preallocated self-attention cache. The arithmetic is exactly T5's (RMS norm,
unscaled attention with relative position bias, ReLU or gated FFN, tied output scaled by
d_model**-0.5 when the config says so); `tests/test_nlu_end_to_end.py` checks it against
HF generate.
"""
from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F

from dialog_agent.nlu.beam import Hypothesis, next_beams
from dialog_agent.nlu.t5.constraints import masks_for
from dialog_agent.nlu.t5.encoding import EOS_ID, PAD_ID


def _transposed(module) -> torch.Tensor:
    """A module's weight in float32; a linear layer's as a contiguous (in, out) matrix. At
    a few rows per step the products are bound by reading the weights, and `x @ W` with W
    stored this way reads them up to a third faster than `F.linear(x, W)` on these CPUs."""
    weight = module.weight.detach().float()
    return weight.t().contiguous() if weight.dim() == 2 else weight


@dataclass
class _Layer:
    """One T5 block's weights: self-attention, cross-attention (decoder blocks only), FFN."""

    self_norm: torch.Tensor
    qkv: torch.Tensor  # (d, 3*inner)
    self_out: torch.Tensor
    ff_norm: torch.Tensor
    wi: torch.Tensor | None
    wi_0: torch.Tensor | None
    wi_1: torch.Tensor | None
    wo: torch.Tensor
    cross_norm: torch.Tensor | None = None
    cross_q: torch.Tensor | None = None
    cross_k: torch.Tensor | None = None
    cross_v: torch.Tensor | None = None
    cross_out: torch.Tensor | None = None


def _layer(block) -> _Layer:
    """The weights of an encoder block ([self, ff]) or a decoder block ([self, cross, ff]),
    linear ones as (in, out) matrices (see _transposed)."""
    w = _transposed
    attention = block.layer[0].SelfAttention
    ff_block = block.layer[-1]
    ff = ff_block.DenseReluDense
    gated = hasattr(ff, "wi_0")
    layer = _Layer(
        self_norm=w(block.layer[0].layer_norm),
        qkv=torch.cat([w(attention.q), w(attention.k), w(attention.v)], dim=1),
        self_out=w(attention.o),
        ff_norm=w(ff_block.layer_norm),
        wi=None if gated else w(ff.wi),
        wi_0=w(ff.wi_0) if gated else None,
        wi_1=w(ff.wi_1) if gated else None,
        wo=w(ff.wo),
    )
    if len(block.layer) == 3:
        cross = block.layer[1].EncDecAttention
        layer.cross_norm = w(block.layer[1].layer_norm)
        layer.cross_q, layer.cross_k, layer.cross_v = w(cross.q), w(cross.k), w(cross.v)
        layer.cross_out = w(cross.o)
    return layer


class FastT5Decoder:
    """Decoding for a `T5ForConditionalGeneration` (weights read once, at construction)."""

    def __init__(self, model, max_length: int = 32) -> None:
        config = model.config
        self.model = model.eval()
        self.heads = config.num_heads
        self.d_kv = config.d_kv
        self.eps = config.layer_norm_epsilon
        self.max_length = max_length
        self.gated = bool(config.is_gated_act)
        act = config.dense_act_fn
        self.act = {"relu": F.relu, "gelu_new": lambda x: F.gelu(x, approximate="tanh"),
                    "gelu": F.gelu, "silu": F.silu}.get(act)
        if self.act is None:
            raise ValueError(f"unsupported T5 activation {act!r}")
        scale = getattr(config, "scale_decoder_outputs", config.tie_word_embeddings)
        self.output_scale = config.d_model ** -0.5 if scale else 1.0
        with torch.no_grad():
            self.embed = model.decoder.embed_tokens.weight.detach().float()
            self.device = self.embed.device
            self.lm_head = model.lm_head.weight.detach().float().t().contiguous()  # (d, vocab)
            self.final_norm = model.decoder.final_layer_norm.weight.detach().float()
            self.layers = [_layer(block) for block in model.decoder.block]
            attention = model.decoder.block[0].layer[0].SelfAttention
            bias = attention.compute_bias(max_length, max_length, device=self.embed.device)
            self.position_bias = bias[0].detach().float()  # (heads, q, k)
            self.encoder_embed = model.encoder.embed_tokens.weight.detach().float()
            self.encoder_layers = [_layer(block) for block in model.encoder.block]
            self.encoder_norm = model.encoder.final_layer_norm.weight.detach().float()
        self._encoder_attention = model.encoder.block[0].layer[0].SelfAttention
        self._encoder_bias = torch.zeros((self.heads, 0, 0), device=self.device)

    def _encoder_position_bias(self, length: int) -> torch.Tensor:
        """(heads, length, length). Bidirectional relative bias depends only on the offset, so
        the bias of a shorter input is the top-left corner of a longer one's."""
        if self._encoder_bias.shape[-1] < length:
            size = max(length, 2 * self._encoder_bias.shape[-1], 32)
            with torch.no_grad():
                self._encoder_bias = self._encoder_attention.compute_bias(size, size, device=self.device)[0].float()
        return self._encoder_bias[:, :length, :length]

    def _ff(self, h: torch.Tensor, layer) -> torch.Tensor:
        if self.gated:
            h = self.act(torch.matmul(h, layer.wi_0)) * torch.matmul(h, layer.wi_1)
        else:
            h = self.act(torch.matmul(h, layer.wi))
        return torch.matmul(h, layer.wo)

    def _norm(self, x: torch.Tensor, weight: torch.Tensor) -> torch.Tensor:
        return weight * (x * torch.rsqrt(x.pow(2).mean(-1, keepdim=True) + self.eps))

    def _split(self, x: torch.Tensor) -> torch.Tensor:
        """(N, L, heads*d_kv) -> (N, heads, L, d_kv)."""
        return x.view(x.shape[0], x.shape[1], self.heads, self.d_kv).transpose(1, 2)

    def encode(self, input_ids: torch.Tensor, attention_mask: torch.Tensor) -> dict:
        """Run the encoder and prepare the per-layer cross-attention keys and values."""
        rows, length = input_ids.shape
        mask = torch.zeros(attention_mask.shape, dtype=self.encoder_embed.dtype, device=self.device)
        mask.masked_fill_(attention_mask == 0, torch.finfo(mask.dtype).min)
        bias = self._encoder_position_bias(length)[None] + mask[:, None, None, :]
        x = F.embedding(input_ids, self.encoder_embed)
        for layer in self.encoder_layers:
            h = self._norm(x, layer.self_norm)
            q, k, v = (self._split(t) for t in torch.matmul(h, layer.qkv).chunk(3, dim=-1))
            attn = F.scaled_dot_product_attention(q, k, v, attn_mask=bias, scale=1.0)
            x = x + torch.matmul(attn.transpose(1, 2).reshape(rows, length, -1), layer.self_out)
            x = x + self._ff(self._norm(x, layer.ff_norm), layer)
        hidden = self._norm(x, self.encoder_norm)
        cross = [
            (self._split(torch.matmul(hidden, layer.cross_k)), self._split(torch.matmul(hidden, layer.cross_v)))
            for layer in self.layers
        ]
        return {"cross": cross, "mask": mask[:, None, None, :]}

    @staticmethod
    def _expand(state: dict, beams: int) -> dict:
        if beams == 1:
            return state
        return {
            "cross": [(k.repeat_interleave(beams, 0), v.repeat_interleave(beams, 0)) for k, v in state["cross"]],
            "mask": state["mask"].repeat_interleave(beams, 0),
        }

    def _new_cache(self, rows: int) -> list[tuple[torch.Tensor, torch.Tensor]]:
        shape = (rows, self.heads, self.max_length, self.d_kv)
        # Positions are written before they are read: no need to zero the buffers.
        return [(torch.empty(shape, device=self.device), torch.empty(shape, device=self.device)) for _ in self.layers]

    def _step(self, tokens: torch.Tensor, position: int, state: dict, cache) -> torch.Tensor:
        """Log-probabilities of the next token for each row, given the previous `tokens`."""
        x = F.embedding(tokens, self.embed)[:, None, :]  # (N, 1, d)
        bias = self.position_bias[None, :, position : position + 1, : position + 1]
        end = position + 1
        for layer, (k_cache, v_cache), (cross_k, cross_v) in zip(self.layers, cache, state["cross"]):
            h = self._norm(x, layer.self_norm)
            q, k, v = (self._split(t) for t in torch.matmul(h, layer.qkv).chunk(3, dim=-1))
            k_cache[:, :, position : position + 1] = k
            v_cache[:, :, position : position + 1] = v
            attn = F.scaled_dot_product_attention(
                q, k_cache[:, :, :end], v_cache[:, :, :end], attn_mask=bias, scale=1.0
            )
            x = x + torch.matmul(attn.transpose(1, 2).reshape(x.shape[0], 1, -1), layer.self_out)
            h = self._norm(x, layer.cross_norm)
            q = self._split(torch.matmul(h, layer.cross_q))
            attn = F.scaled_dot_product_attention(q, cross_k, cross_v, attn_mask=state["mask"], scale=1.0)
            x = x + torch.matmul(attn.transpose(1, 2).reshape(x.shape[0], 1, -1), layer.cross_out)
            x = x + self._ff(self._norm(x, layer.ff_norm), layer)
        x = self._norm(x[:, 0], self.final_norm) * self.output_scale
        return torch.log_softmax(torch.matmul(x, self.lm_head), dim=-1)

    @torch.inference_mode()
    def greedy(self, input_ids: torch.Tensor, attention_mask: torch.Tensor, max_new_tokens: int | None = None,
               constraints: list | None = None):
        """One token list per input row (eos excluded), with its summed log-probability.
        `constraints` (one per row, see constraints.py) restrict the tokens offered."""
        steps = min(max_new_tokens or self.max_length, self.max_length)
        input_ids, attention_mask = input_ids.to(self.device), attention_mask.to(self.device)
        state = self.encode(input_ids, attention_mask)
        rows = input_ids.shape[0]
        cache = self._new_cache(rows)
        tokens = torch.full((rows,), PAD_ID, dtype=torch.long, device=self.device)
        done = torch.zeros(rows, dtype=torch.bool, device=self.device)
        scores = torch.zeros(rows, device=self.device)
        out = []
        written: list[list[int]] = [[] for _ in range(rows)]
        for position in range(steps):
            logp = self._step(tokens, position, state, cache)
            if constraints is not None:
                mask = masks_for(constraints, written, logp.shape[-1])
                if mask is not None:
                    logp = logp + mask.to(logp.device)
            best, tokens = logp.max(dim=-1)
            if constraints is not None:
                for row, token in enumerate(tokens.tolist()):
                    written[row].append(token)
            scores += torch.where(done, torch.zeros_like(best), best)
            tokens = torch.where(done, torch.full_like(tokens, PAD_ID), tokens)
            out.append(tokens)
            done |= tokens == EOS_ID
            if bool(done.all()):
                break
        seqs = torch.stack(out, dim=1).tolist()
        result = []
        for row, score in zip(seqs, scores.tolist()):
            kept = row[: row.index(EOS_ID)] if EOS_ID in row else row
            result.append([Hypothesis(tokens=kept, score=score)])
        return result

    @torch.inference_mode()
    def beam(
        self,
        input_ids: torch.Tensor,
        attention_mask: torch.Tensor,
        num_beams: int = 4,
        length_penalty: float = 1.0,
        max_new_tokens: int | None = None,
        constraints: list | None = None,
    ) -> list[list[Hypothesis]]:
        """Beam search; per input row the finished hypotheses, best first (score = summed
        log-probability / length**length_penalty, as in HF with early stopping)."""
        if num_beams <= 1:
            return self.greedy(input_ids, attention_mask, max_new_tokens, constraints)
        steps = min(max_new_tokens or self.max_length, self.max_length)
        input_ids, attention_mask = input_ids.to(self.device), attention_mask.to(self.device)
        batch = input_ids.shape[0]
        k = num_beams
        state = self._expand(self.encode(input_ids, attention_mask), k)
        cache = self._new_cache(batch * k)
        dev = self.device
        tokens = torch.full((batch * k,), PAD_ID, dtype=torch.long, device=dev)
        beam_scores = torch.full((batch, k), float("-inf"), device=dev)
        beam_scores[:, 0] = 0.0
        history = torch.zeros((batch * k, 0), dtype=torch.long, device=dev)
        finished: list[list[Hypothesis]] = [[] for _ in range(batch)]
        open_rows = [True] * batch
        for position in range(steps):
            logp = self._step(tokens, position, state, cache)
            vocab = logp.shape[-1]
            if constraints is not None:
                per_row = [constraints[r // k] for r in range(batch * k)]
                mask = masks_for(per_row, history.tolist(), vocab)
                if mask is not None:
                    logp = logp + mask.to(logp.device)
            total = (beam_scores.view(-1, 1) + logp).view(batch, k * vocab)
            top_scores, top_index = total.topk(2 * k, dim=1)
            step = next_beams(top_scores.tolist(), top_index.tolist(), vocab, k, EOS_ID, PAD_ID, open_rows)
            if step.ended:
                history_list = history.tolist()
                length = position + 1
                for b, row, score in step.ended:
                    finished[b].append(Hypothesis(tokens=history_list[row], score=score / length**length_penalty))
            next_rows, next_tokens, next_scores = step.rows, step.tokens, step.scores
            for b in range(batch):
                if len(finished[b]) >= k:
                    open_rows[b] = False
            if not any(open_rows):
                break
            index = torch.tensor(next_rows, device=dev)
            tokens = torch.tensor(next_tokens, device=dev)
            beam_scores = torch.tensor(next_scores, device=dev).view(batch, k)
            history = torch.cat([history.index_select(0, index), tokens[:, None]], dim=1)
            end = position + 1
            for k_cache, v_cache in cache:
                k_cache[:, :, :end] = k_cache[:, :, :end].index_select(0, index)
                v_cache[:, :, :end] = v_cache[:, :, :end].index_select(0, index)
        results = []
        history_list = history.tolist()
        beam_scores = beam_scores.cpu()
        for b in range(batch):
            hyps = finished[b]
            if not hyps:  # nothing ended within max_length: return the open beams
                length = max(history.shape[1], 1)
                hyps = [
                    Hypothesis(tokens=history_list[b * k + j], score=float(beam_scores[b, j]) / length**length_penalty)
                    for j in range(k)
                    if beam_scores[b, j] > float("-inf")
                ]
            results.append(sorted(hyps, key=lambda h: h.score, reverse=True)[:k])
        return results

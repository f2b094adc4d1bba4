"""A small decoder that writes meanings over frozen encoder features, copying by pointing.

A meaning (`pour milk, #bowl`) is a verb, then at most two arguments, each a span of what
the user said, `#`-marked when pointing grounds it. So the decoder's output vocabulary is
tiny: the verbs, `#`, `,` and end, plus one "copy piece j" choice per utterance piece of
the encoder input. A step costs a few small matrix products instead of a softmax over
30,522 WordPiece pieces, and an argument can only be something the user said.

Output ids: 0 = start, 1 = end, 2 = `#`, 3 = `,`, 4.. = verbs; `FIXED + j` copies piece j.
The embedding of a copy token is a projection of the encoder state of the copied piece.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field

import torch
import torch.nn.functional as F
from torch import nn

START, END, HASH, COMMA = 0, 1, 2, 3
SPECIAL = 4


@dataclass
class PointerConfig:
    """Shape of the decoder; `verbs` fixes the verb ids (index + SPECIAL)."""

    feature_width: int
    verbs: list[str] = field(default_factory=list)
    d_model: int = 256
    heads: int = 4
    d_ff: int = 1024
    adapter_layers: int = 1
    decoder_layers: int = 2
    max_length: int = 16
    max_pieces: int = 128
    dropout: float = 0.1

    @property
    def fixed(self) -> int:
        return SPECIAL + len(self.verbs)

    def to_dict(self) -> dict:
        return asdict(self)


class _Block(nn.Module):
    """Pre-norm transformer block: self-attention, optional cross-attention, feed-forward."""

    def __init__(self, d: int, heads: int, d_ff: int, dropout: float, cross: bool) -> None:
        super().__init__()
        self.heads = heads
        self.norm1 = nn.LayerNorm(d)
        self.qkv = nn.Linear(d, 3 * d)
        self.out = nn.Linear(d, d)
        self.cross = cross
        if cross:
            self.norm2 = nn.LayerNorm(d)
            self.cross_q = nn.Linear(d, d)
            self.cross_kv = nn.Linear(d, 2 * d)
            self.cross_out = nn.Linear(d, d)
        self.norm3 = nn.LayerNorm(d)
        self.ff1 = nn.Linear(d, d_ff)
        self.ff2 = nn.Linear(d_ff, d)
        self.dropout = nn.Dropout(dropout)

    def _split(self, x: torch.Tensor) -> torch.Tensor:
        n, length, d = x.shape
        return x.view(n, length, self.heads, d // self.heads).transpose(1, 2)

    def _merge(self, x: torch.Tensor) -> torch.Tensor:
        n, h, length, k = x.shape
        return x.transpose(1, 2).reshape(n, length, h * k)

    def memory_kv(self, memory: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        k, v = self.cross_kv(memory).chunk(2, dim=-1)
        return self._split(k), self._split(v)

    def forward(self, x: torch.Tensor, self_mask: torch.Tensor | None, memory_kv=None, memory_mask=None,
                cache: list | None = None) -> torch.Tensor:
        """`cache` (incremental decoding): [k, v] of the earlier positions, extended in place."""
        q, k, v = (self._split(t) for t in self.qkv(self.norm1(x)).chunk(3, dim=-1))
        if cache is not None:
            if cache:
                k = torch.cat([cache[0], k], dim=2)
                v = torch.cat([cache[1], v], dim=2)
            cache[:] = [k, v]
        attn = F.scaled_dot_product_attention(q, k, v, attn_mask=self_mask)
        x = x + self.dropout(self.out(self._merge(attn)))
        if self.cross:
            q = self._split(self.cross_q(self.norm2(x)))
            attn = F.scaled_dot_product_attention(q, memory_kv[0], memory_kv[1], attn_mask=memory_mask)
            x = x + self.dropout(self.cross_out(self._merge(attn)))
        return x + self.dropout(self.ff2(self.dropout(F.gelu(self.ff1(self.norm3(x))))))


def _t(linear: nn.Linear) -> tuple[torch.Tensor, torch.Tensor]:
    """A linear layer as a contiguous (in, out) matrix and its bias: at a few rows per step
    `x @ W + b` reads the weights faster than `F.linear` (see t5.fast_decode._transposed)."""
    return linear.weight.detach().t().contiguous(), linear.bias.detach()


def _fast_block_step(block: _Block, w: dict, x: torch.Tensor, memory_kv, memory_mask, cache: list) -> torch.Tensor:
    """`_Block.forward` for one position in eval mode, on (N, d) rows, without module calls.
    `cache`: [keys and values of the earlier positions] (its own layout), extended in place."""
    n, d = x.shape
    heads, dk = block.heads, d // block.heads
    h = F.layer_norm(x, (d,), block.norm1.weight, block.norm1.bias, block.norm1.eps)
    qkv = torch.addmm(w["qkv"][1], h, w["qkv"][0]).view(n, 3, heads, 1, dk)
    # keys and values of all positions as one (n, 2, heads, positions, dk) tensor: one cat per
    # step here and one reorder per step in the beam search, instead of two each
    kv = torch.cat([cache[0], qkv[:, 1:]], dim=3) if cache else qkv[:, 1:]
    cache[:] = [kv]
    attn = F.scaled_dot_product_attention(qkv[:, 0], kv[:, 0], kv[:, 1]).reshape(n, d)
    x = x + torch.addmm(w["out"][1], attn, w["out"][0])
    h = F.layer_norm(x, (d,), block.norm2.weight, block.norm2.bias, block.norm2.eps)
    q = torch.addmm(w["cross_q"][1], h, w["cross_q"][0]).view(n, heads, 1, dk)
    attn = F.scaled_dot_product_attention(q, memory_kv[0], memory_kv[1], attn_mask=memory_mask).reshape(n, d)
    x = x + torch.addmm(w["cross_out"][1], attn, w["cross_out"][0])
    h = F.layer_norm(x, (d,), block.norm3.weight, block.norm3.bias, block.norm3.eps)
    return x + torch.addmm(w["ff2"][1], F.gelu(torch.addmm(w["ff1"][1], h, w["ff1"][0])), w["ff2"][0])


class PointerDecoder(nn.Module):
    """Adapter over the frozen features + causal decoder with a fixed head and a copy head."""

    _fast: list | None = None

    def train(self, mode: bool = True):
        self._fast = None  # transposed weights are rebuilt from the (possibly changed) parameters
        return super().train(mode)

    def _fast_weights(self) -> list[dict]:
        if self._fast is None:
            names = ("qkv", "out", "cross_q", "cross_out", "ff1", "ff2")
            self._fast = [{name: _t(getattr(block, name)) for name in names} for block in self.blocks]
        return self._fast

    def __init__(self, config: PointerConfig) -> None:
        super().__init__()
        self.config = config
        d = config.d_model
        self.in_proj = nn.Linear(config.feature_width, d)
        self.in_norm = nn.LayerNorm(d)
        self.adapter = nn.ModuleList(
            [_Block(d, config.heads, config.d_ff, config.dropout, cross=False) for _ in range(config.adapter_layers)]
        )
        self.memory_norm = nn.LayerNorm(d)
        self.fixed_embed = nn.Embedding(config.fixed, d)
        self.copy_embed = nn.Linear(d, d)
        self.positions = nn.Embedding(config.max_length, d)
        self.blocks = nn.ModuleList(
            [_Block(d, config.heads, config.d_ff, config.dropout, cross=True) for _ in range(config.decoder_layers)]
        )
        self.final_norm = nn.LayerNorm(d)
        self.fixed_head = nn.Linear(d, config.fixed)
        self.pointer_q = nn.Linear(d, d)
        self.pointer_k = nn.Linear(d, d)

    # -- encoder side -----------------------------------------------------------------------
    def encode(self, features: torch.Tensor, mask: torch.Tensor, copyable: torch.Tensor | None = None) -> dict:
        """features (N, L, width), mask (N, L) bool (True = a piece) -> the decoder's memory.
        `copyable` (N, L) bool marks the pieces a copy may point at (default: all of `mask`)."""
        x = self.in_norm(self.in_proj(features.float()))
        bias = torch.zeros(mask.shape, dtype=x.dtype, device=x.device).masked_fill(~mask, float("-inf"))
        bias = bias[:, None, None, :]
        for block in self.adapter:
            x = block(x, bias)
        memory = self.memory_norm(x)
        return {
            "memory": memory,
            "bias": bias,
            "kv": [block.memory_kv(memory) for block in self.blocks],
            "keys": self.pointer_k(memory),
            "copy": self.copy_embed(memory),
            "pointer_bias": torch.zeros(mask.shape, dtype=x.dtype, device=x.device).masked_fill(
                ~(mask if copyable is None else copyable), float("-inf"))[:, None, :],
        }

    @staticmethod
    def expand(state: dict, beams: int) -> dict:
        if beams == 1:
            return state
        rep = lambda t: t.repeat_interleave(beams, 0)  # noqa: E731
        return {"memory": rep(state["memory"]), "bias": rep(state["bias"]),
                "kv": [(rep(k), rep(v)) for k, v in state["kv"]], "keys": rep(state["keys"]),
                "copy": rep(state["copy"]), "pointer_bias": rep(state["pointer_bias"])}

    def embed(self, tokens: torch.Tensor, state: dict, start: int = 0) -> torch.Tensor:
        """tokens (N, T) in output-id space -> (N, T, d), positions from `start`."""
        fixed = self.config.fixed
        is_copy = tokens >= fixed
        fixed_part = F.embedding(tokens.clamp(max=fixed - 1), self.fixed_embed.weight)
        index = (tokens - fixed).clamp(min=0)
        copy_part = torch.gather(state["copy"], 1, index[..., None].expand(-1, -1, state["copy"].shape[-1]))
        x = torch.where(is_copy[..., None], copy_part, fixed_part)
        positions = torch.arange(start, start + tokens.shape[1], device=tokens.device)
        return x + F.embedding(positions, self.positions.weight)[None]

    def logits(self, h: torch.Tensor, state: dict) -> torch.Tensor:
        """(N, T, d) -> (N, T, fixed + L): fixed ids, then one score per encoder piece."""
        norm = self.final_norm  # functional calls: the modules' own ops, without their call overhead
        h = F.layer_norm(h, norm.normalized_shape, norm.weight, norm.bias, norm.eps)
        fixed = F.linear(h, self.fixed_head.weight, self.fixed_head.bias)
        query = F.linear(h, self.pointer_q.weight, self.pointer_q.bias)
        pointer = torch.matmul(query, state["keys"].transpose(1, 2)) / math.sqrt(h.shape[-1])
        pointer = pointer + state["pointer_bias"]
        return torch.cat([fixed, pointer], dim=-1)

    def forward(self, features: torch.Tensor, mask: torch.Tensor, copyable: torch.Tensor,
                tokens: torch.Tensor) -> torch.Tensor:
        """Teacher forcing: logits for every next token of `tokens` (N, T, starting with START)."""
        state = self.encode(features, mask, copyable)
        x = self.embed(tokens, state)
        length = tokens.shape[1]
        causal = torch.full((length, length), float("-inf"), device=x.device).triu(1)
        for block, kv in zip(self.blocks, state["kv"]):
            x = block(x, causal, kv, state["bias"])
        return self.logits(x, state)

    def step(self, tokens: torch.Tensor, position: int, state: dict, caches: list[list]) -> torch.Tensor:
        """Incremental decoding: log-probabilities (N, fixed + L) of the token after `tokens` (N,)."""
        x = self.embed(tokens[:, None], state, start=position)
        if self.training:
            for block, kv, cache in zip(self.blocks, state["kv"], caches):
                x = block(x, None, kv, state["bias"], cache=cache)
            return torch.log_softmax(self.logits(x, state)[:, 0], dim=-1)
        x = x[:, 0]
        for block, weights, kv, cache in zip(self.blocks, self._fast_weights(), state["kv"], caches):
            x = _fast_block_step(block, weights, x, kv, state["bias"], cache)
        return torch.log_softmax(self.logits(x[:, None], state)[:, 0], dim=-1)

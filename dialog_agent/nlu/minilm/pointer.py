"""A small decoder that writes meanings over frozen encoder features, copying by pointing
(torch: the module that is trained; `pointer_runtime.py` runs the same arithmetic in numpy).

A meaning (`pour milk, #bowl`) is a verb, then at most two arguments, each a span of what
the user said, `#`-marked when pointing grounds it. So the decoder's output vocabulary is
tiny: the verbs, `#`, `,` and end, plus one "copy piece j" choice per utterance piece of
the encoder input. A step costs a few small matrix products instead of a softmax over
30,522 WordPiece pieces, and an argument can only be something the user said.

Output ids (`pointer_config.py`): 0 = start, 1 = end, 2 = `#`, 3 = `,`, 4.. = verbs;
`FIXED + j` copies piece j. The embedding of a copy token is a projection of the encoder
state of the copied piece.
"""
from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import nn

from dialog_agent.nlu.minilm.pointer_config import COMMA, END, HASH, SPECIAL, START, PointerConfig
from dialog_agent.nlu.minilm.pointer_runtime import PointerRuntime

__all__ = ["COMMA", "END", "HASH", "SPECIAL", "START", "PointerConfig", "PointerDecoder"]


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

    def forward(self, x: torch.Tensor, self_mask: torch.Tensor | None, memory_kv=None,
                memory_mask=None) -> torch.Tensor:
        q, k, v = (self._split(t) for t in self.qkv(self.norm1(x)).chunk(3, dim=-1))
        attn = F.scaled_dot_product_attention(q, k, v, attn_mask=self_mask)
        x = x + self.dropout(self.out(self._merge(attn)))
        if self.cross:
            q = self._split(self.cross_q(self.norm2(x)))
            attn = F.scaled_dot_product_attention(q, memory_kv[0], memory_kv[1], attn_mask=memory_mask)
            x = x + self.dropout(self.cross_out(self._merge(attn)))
        return x + self.dropout(self.ff2(self.dropout(F.gelu(self.ff1(self.norm3(x))))))


class PointerDecoder(nn.Module):
    """Adapter over the frozen features + causal decoder with a fixed head and a copy head."""

    def runtime(self) -> PointerRuntime:
        """The numpy engine with this decoder's current weights (what `predict` runs)."""
        return PointerRuntime(self.config, {k: v.detach().float().numpy() for k, v in self.state_dict().items()})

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

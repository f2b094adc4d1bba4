"""The few ONNX protobuf messages `bert_graph` writes (model, graph, node, attribute,
tensor, value info), in protobuf's wire format, without the `onnx` package.

A message is a list of byte pieces (bytes or memoryviews of numpy arrays) that is joined
once, in `serialize`: the 90 MB of encoder weights are copied into the model bytes once,
not once per level of nesting. Field numbers are those of onnx.proto (ONNX IR version 8).
"""
from __future__ import annotations

import struct

import numpy as np

FLOAT, INT64 = 1, 7  # TensorProto.DataType
_TYPES = {np.dtype(np.float32): FLOAT, np.dtype(np.int64): INT64}
_ATTRIBUTE_FLOAT, _ATTRIBUTE_INT, _ATTRIBUTE_INTS = 1, 2, 7  # AttributeProto.AttributeType
IR_VERSION = 8

Message = list  # of bytes / memoryview pieces


def _varint(n: int) -> bytes:
    n &= (1 << 64) - 1  # negative numbers as two's complement, as protobuf writes int64
    out = bytearray()
    while n > 0x7F:
        out.append(n & 0x7F | 0x80)
        n >>= 7
    out.append(n)
    return bytes(out)


def _size(message: Message) -> int:
    return sum(piece.nbytes if isinstance(piece, memoryview) else len(piece) for piece in message)


def _int(field: int, n: int) -> bytes:
    return _varint(field << 3) + _varint(n)


def _nested(field: int, message: Message | bytes) -> Message:
    message = [message] if isinstance(message, (bytes, memoryview)) else message
    return [_varint(field << 3 | 2), _varint(_size(message)), *message]


def _text(field: int, text: str) -> Message:
    return _nested(field, text.encode())


def tensor(name: str, array: np.ndarray) -> Message:
    """A TensorProto holding `array` (float32 or int64) as raw little-endian data."""
    array = np.ascontiguousarray(array)
    out: Message = [_int(1, d) for d in array.shape]
    out += [_int(2, _TYPES[array.dtype]), *_text(8, name)]
    return out + _nested(9, memoryview(array.reshape(-1)).cast("B"))


def _attribute(name: str, value: float | int | list[int]) -> Message:
    out = _text(1, name)
    if isinstance(value, float):
        return out + [_varint(2 << 3 | 5), struct.pack("<f", value), _int(20, _ATTRIBUTE_FLOAT)]
    if isinstance(value, int):
        return out + [_int(3, value), _int(20, _ATTRIBUTE_INT)]
    return out + [_int(8, v) for v in value] + [_int(20, _ATTRIBUTE_INTS)]


def node(op: str, inputs: list[str], outputs: list[str], **attributes: float | int | list[int]) -> Message:
    """A NodeProto of the default domain."""
    out: Message = [piece for name in inputs for piece in _text(1, name)]
    out += [piece for name in outputs for piece in _text(2, name)] + _text(4, op)
    return out + [piece for key, value in attributes.items() for piece in _nested(5, _attribute(key, value))]


def value_info(name: str, elem_type: int, dims: list[int | str]) -> Message:
    """A ValueInfoProto of a tensor; a str dimension is a named (symbolic) one."""
    shape: Message = []
    for d in dims:
        shape += _nested(1, _int(1, d) if isinstance(d, int) else _text(2, d))
    tensor_type = [_int(1, elem_type), *_nested(2, shape)]
    return _text(1, name) + _nested(2, _nested(1, tensor_type))


def serialize(nodes: list[Message], initializers: list[Message], inputs: list[Message], outputs: list[Message],
              opset: int = 17) -> bytes:
    """The ModelProto bytes of one graph, for ONNX Runtime's `InferenceSession`."""
    graph: Message = [piece for n in nodes for piece in _nested(1, n)] + _text(2, "graph")
    graph += [piece for t in initializers for piece in _nested(5, t)]
    graph += [piece for i in inputs for piece in _nested(11, i)] + [piece for o in outputs for piece in _nested(12, o)]
    model = [_int(1, IR_VERSION), *_text(2, "dialog-agent"), *_nested(7, graph), *_nested(8, [_int(2, opset)])]
    return b"".join(model)

"""Codecs: a domain's JSON value on one side, an element of a Gymnasium space on the other.

A domain's observation is JSON (`api.rs`'s `Observation` as serde writes it). Where its type is
bounded (an enum of unit variants, small integers, fixed-size grids of codes, an optional code,
a struct of those) a codec presents it as a `Discrete`, `MultiDiscrete` or `Dict` space;
`Json()` is the fallback where it is not (floats, unbounded lists): the canonical JSON text.
`ModelEnv` presents observations through one, and an `Adapter` names the one of its domain.
"""

from __future__ import annotations

import json
import string
from typing import Any

import numpy as np
from gymnasium import spaces


class Codec:
    """A JSON value ↔ an element of `self.space`."""

    space: spaces.Space

    def encode(self, value: Any) -> Any:
        raise NotImplementedError

    def decode(self, element: Any) -> Any:
        raise NotImplementedError


class Choice(Codec):
    """One of a fixed list of JSON values (an enum's variants): `Discrete(len(values))`."""

    def __init__(self, values: list):
        self.values = list(values)
        self.space = spaces.Discrete(len(self.values))

    def encode(self, value: Any) -> np.int64:
        try:
            return np.int64(self.values.index(value))
        except ValueError:
            raise ValueError(f"{value!r} is none of {self.values!r}") from None

    def decode(self, element: Any) -> Any:
        return self.values[int(element)]


class Integer(Codec):
    """An integer in `low..=high`: `Discrete(high - low + 1, start=low)`."""

    def __init__(self, low: int, high: int):
        self.low, self.high = low, high
        self.space = spaces.Discrete(high - low + 1, start=low)

    def encode(self, value: Any) -> np.int64:
        if not isinstance(value, int) or not self.low <= value <= self.high:
            raise ValueError(f"{value!r} is not an integer in {self.low}..={self.high}")
        return np.int64(value)

    def decode(self, element: Any) -> int:
        return int(element)


class Optional(Codec):
    """A value of `inner` (a `Discrete` codec) or null: 0 is null, k + 1 is `inner`'s k."""

    def __init__(self, inner: Codec):
        assert isinstance(inner.space, spaces.Discrete)
        self.inner = inner
        self.space = spaces.Discrete(int(inner.space.n) + 1)

    def encode(self, value: Any) -> np.int64:
        if value is None:
            return np.int64(0)
        return np.int64(int(self.inner.encode(value)) - int(self.inner.space.start) + 1)

    def decode(self, element: Any) -> Any:
        k = int(element)
        return None if k == 0 else self.inner.decode(k - 1 + int(self.inner.space.start))


class Ints(Codec):
    """A (nested) JSON array of integers, each in `0..high` where `highs` has the same shape:
    `MultiDiscrete(highs)`. A position `[x, y]` in a W × H grid is `Ints([W, H])`; a 3 × 3 view
    of 13 cell codes is `Grid((3, 3), 13)`."""

    def __init__(self, highs: Any):
        self.highs = np.asarray(highs, dtype=np.int64)
        self.space = spaces.MultiDiscrete(self.highs)

    def encode(self, value: Any) -> np.ndarray:
        array = np.asarray(value, dtype=np.int64)
        if array.shape != self.highs.shape or (array < 0).any() or (array >= self.highs).any():
            raise ValueError(f"{value!r} is not of shape {self.highs.shape} within {self.highs.tolist()}")
        return array

    def decode(self, element: Any) -> list:
        return np.asarray(element).tolist()


def Grid(shape: tuple, values: int) -> Ints:  # noqa: N802 (a codec's constructor)
    """A grid of `shape` whose cells are codes in `0..values`."""
    return Ints(np.full(shape, values, dtype=np.int64))


class Record(Codec):
    """A JSON object of fixed fields, each with its codec: `Dict`."""

    def __init__(self, fields: dict[str, Codec]):
        self.fields = dict(fields)
        self.space = spaces.Dict({name: codec.space for name, codec in self.fields.items()})

    def encode(self, value: Any) -> dict:
        if not isinstance(value, dict) or set(value) != set(self.fields):
            raise ValueError(f"{value!r} does not have the fields {sorted(self.fields)}")
        return {name: codec.encode(value[name]) for name, codec in self.fields.items()}

    def decode(self, element: Any) -> dict:
        return {name: codec.decode(element[name]) for name, codec in self.fields.items()}


class Json(Codec):
    """Any JSON value, as its canonical text (`Text`): where the domain's type is not bounded."""

    def __init__(self, max_length: int = 65536):
        self.space = spaces.Text(max_length=max_length, charset=string.printable)

    def encode(self, value: Any) -> str:
        return json.dumps(value, sort_keys=True, separators=(",", ":"))

    def decode(self, element: Any) -> Any:
        return json.loads(element)

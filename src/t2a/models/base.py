"""`T2AModel`, the base of every typed value, and `Array`, its numpy array fields.

Subclass `T2AModel` for a new model (frozen, unknown fields refused) and
annotate an array field ``Annotated[np.ndarray, Array(dtype, shape)]``.

Arrays inside models are validated for dtype, shape and finiteness, copied and
made read-only, so a model is a pure value. In JSON an array is a nested list,
or, for big grids declared ``compact``, ``{"dtype", "shape", "base64"}`` of its
little-endian bytes in C order (booleans packed eight to a byte, dtype ``"bits"``).
"""

from __future__ import annotations

import base64
from collections.abc import Sequence
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict
from pydantic_core import core_schema

__all__ = ["Array", "T2AModel"]

_KINDS = {"f": "float", "i": "int", "u": "int", "b": "bool"}


class Array:
    """Annotation for a numpy array field: ``Annotated[np.ndarray, Array(dtype, shape)]``.

    Args:
        dtype: the stored dtype (``float``, ``np.int32``, ``bool``...).
        shape: expected shape; ``None`` for a free dimension.
        compact: serialize to base64 bytes instead of nested lists (for big grids).
    """

    def __init__(self, dtype: Any, shape: Sequence[int | None], *, compact: bool = False) -> None:
        self.dtype = np.dtype(dtype)
        self.shape = tuple(shape)
        self.compact = compact

    # --- validation -------------------------------------------------------
    def _decode(self, value: Any) -> Any:
        if isinstance(value, dict):
            try:
                raw = base64.b64decode(value["base64"], validate=True)
                shape = tuple(int(n) for n in value["shape"])
                if value["dtype"] == "bits":
                    count = int(np.prod(shape))
                    bits = np.unpackbits(np.frombuffer(raw, dtype=np.uint8), count=count)
                    return bits.astype(bool).reshape(shape)
                dtype = np.dtype(value["dtype"]).newbyteorder("<")
                return np.frombuffer(raw, dtype=dtype).reshape(shape)
            except (KeyError, TypeError, ValueError) as exc:
                raise ValueError(
                    "a compact array needs 'dtype', 'shape' and 'base64' that agree"
                ) from exc
        return value

    def validate(self, value: Any) -> np.ndarray:
        value = self._decode(value)
        try:
            arr = np.asarray(value)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"expected an array of {self.dtype.name}: {exc}") from exc
        if arr.dtype == object:
            raise ValueError(f"expected a rectangular array of {self.dtype.name}")
        kind = self.dtype.kind
        if arr.size and _KINDS.get(arr.dtype.kind) is None:
            raise ValueError(f"expected numbers, got an array of {arr.dtype}")
        if kind == "b":
            if arr.dtype.kind != "b" and arr.size and not np.isin(arr, (0, 1)).all():
                raise ValueError("expected booleans (or 0 and 1)")
            arr = arr.astype(bool)
        elif kind in "iu":
            if arr.dtype.kind == "f":
                if not np.isfinite(arr).all():
                    raise ValueError("expected integers, got NaN or infinity")
                if not (arr == np.round(arr)).all():
                    raise ValueError("expected integers, got fractional values")
            arr = arr.astype(self.dtype)
        else:
            arr = arr.astype(self.dtype)
            if not np.isfinite(arr).all():
                bad = int((~np.isfinite(arr)).sum())
                raise ValueError(f"holds {bad} NaN or infinite value(s); all must be finite")
        if arr.ndim == 0 and len(self.shape) == 1 and arr.size == 0:
            arr = arr.reshape(0)
        if arr.size == 0 and arr.ndim != len(self.shape):
            arr = arr.reshape(tuple(0 if n is None else n for n in self.shape))
        if arr.ndim != len(self.shape) or any(
            want is not None and got != want for got, want in zip(arr.shape, self.shape)
        ):
            want = "(" + ", ".join("n" if n is None else str(n) for n in self.shape) + ")"
            raise ValueError(f"expected shape {want}, got {arr.shape}")
        arr = np.array(arr, dtype=self.dtype, copy=True, order="C")
        arr.setflags(write=False)
        return arr

    # --- serialization ----------------------------------------------------
    def serialize(self, arr: np.ndarray) -> Any:
        if self.compact and self.dtype.kind == "b":
            return {
                "dtype": "bits",
                "shape": list(arr.shape),
                "base64": base64.b64encode(np.packbits(arr, axis=None).tobytes()).decode("ascii"),
            }
        if self.compact:
            data = np.ascontiguousarray(arr, dtype=self.dtype.newbyteorder("<"))
            return {
                "dtype": self.dtype.str.lstrip("<>|="),
                "shape": list(arr.shape),
                "base64": base64.b64encode(data.tobytes()).decode("ascii"),
            }
        return arr.tolist()

    def __get_pydantic_core_schema__(self, source: Any, handler: Any) -> core_schema.CoreSchema:
        return core_schema.no_info_plain_validator_function(
            self.validate,
            serialization=core_schema.plain_serializer_function_ser_schema(
                self.serialize, when_used="json"
            ),
        )

    def __get_pydantic_json_schema__(self, schema: Any, handler: Any) -> dict[str, Any]:
        return {
            "description": f"array of {self.dtype.name} with shape {self.shape}",
            "anyOf": [{"type": "array"}, {"type": "object"}],
        }


def _values_equal(a: Any, b: Any) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (
            isinstance(a, np.ndarray)
            and isinstance(b, np.ndarray)
            and a.dtype == b.dtype
            and np.array_equal(a, b)
        )
    if isinstance(a, (tuple, list)) and isinstance(b, (tuple, list)):
        return len(a) == len(b) and all(_values_equal(x, y) for x, y in zip(a, b))
    return bool(a == b)


class T2AModel(BaseModel):
    """Base of every core model: frozen, strict about unknown fields, array-aware.

    Equality compares arrays by value; ``repr`` summarises arrays by shape and
    dtype instead of printing them whole.
    """

    model_config = ConfigDict(frozen=True, extra="forbid", validate_default=True)

    def __eq__(self, other: object) -> bool:
        if type(self) is not type(other):
            return NotImplemented
        assert isinstance(other, BaseModel)
        return all(
            _values_equal(getattr(self, name), getattr(other, name))
            for name in type(self).model_fields
        )

    __hash__ = None  # type: ignore[assignment]  # arrays inside: not hashable

    def __repr_args__(self) -> Any:
        for name, value in super().__repr_args__():
            if isinstance(value, np.ndarray):
                yield name, _ArrayRepr(value)
            else:
                yield name, value


class _ArrayRepr:
    def __init__(self, arr: np.ndarray) -> None:
        self.arr = arr

    def __repr__(self) -> str:
        if self.arr.size <= 8:
            return f"array({self.arr.tolist()})"
        return f"array<{self.arr.dtype.name} {'x'.join(map(str, self.arr.shape))}>"

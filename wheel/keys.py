"""Parallel keys (DIN 6885-1): the table a hub's keyway and its boss are sized from."""

from __future__ import annotations

from dataclasses import dataclass

# DIN 6885-1 parallel keys: shaft over, shaft up to, key width b, key height h,
# keyway depth in the shaft t1 and in the hub t2 (mm)
DIN6885 = ((6, 8, 2, 2, 1.2, 1.0), (8, 10, 3, 3, 1.8, 1.4), (10, 12, 4, 4, 2.5, 1.8), (12, 17, 5, 5, 3.0, 2.3),
           (17, 22, 6, 6, 3.5, 2.8), (22, 30, 8, 7, 4.0, 3.3))
KEY_LENGTHS = (6, 8, 10, 12, 14, 16, 18, 20, 22, 25, 28, 32, 36, 40, 45, 50)  # DIN 6885 standard lengths

@dataclass(frozen=True)
class Key:
    width: float  # b
    height: float  # h
    shaft_depth: float  # t1
    hub_depth: float  # t2: the keyway reaches bore/2 + t2 from the centre
    length: float

    @property
    def designation(self) -> str:
        return f"DIN 6885 A {self.width:g} x {self.height:g} x {self.length:g}"


def din6885_key(shaft: float, length: float) -> Key:
    """The key for a shaft diameter, at the shortest standard length that spans `length`."""
    for lo, hi, b, h, t1, t2 in DIN6885:
        if lo < shaft <= hi:
            return Key(b, h, t1, t2, next((L for L in KEY_LENGTHS if L >= length), KEY_LENGTHS[-1]))
    raise ValueError(f"DIN 6885 keys here cover shafts over {DIN6885[0][0]} up to {DIN6885[-1][1]} mm")

"""Vehicle positions and headings from (lane, lane position), vectorised over all vehicles.

Reading ``getPosition`` and ``getAngle`` for every vehicle every step costs two libsumo calls each;
the lane's polyline gives the same numbers. SUMO (without the sublane model) keeps a vehicle on its
lane's centre line, with its front bumper at ``lanepos`` metres along the lane, so

    x = P_k + (s' - S_k) u_k,     heading = u_k,     s' = lanepos * shape_length / lane_length,

where segment ``k`` of the lane's shape starts at point ``P_k`` at arc length ``S_k`` with unit
direction ``u_k`` (SUMO's lane length can differ slightly from the drawn shape: ``s'`` rescales).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

__all__ = ["LaneGeometry"]


@dataclass(frozen=True)
class LaneGeometry:
    """Flat segment tables of every lane's shape, in the order of a lane-id list."""

    seg_start: FloatArray  # (S, 2) [m]
    seg_dir: FloatArray  # (S, 2) unit direction
    seg_s: FloatArray  # (S,) global arc coordinate of each segment start [m]
    lane_base: FloatArray  # (L,) global arc coordinate of each lane's start [m]
    lane_first: NDArray[np.intp]  # (L,) first segment of each lane
    lane_count: NDArray[np.intp]  # (L,) number of segments
    shape_scale: FloatArray  # (L,) shape length / lane length
    speed_limit: FloatArray  # (L,) [m/s]
    length: FloatArray  # (L,) SUMO lane length [m]

    @classmethod
    def from_net(cls, net_file: str | Path, lane_ids: list[str] | tuple[str, ...]) -> LaneGeometry:
        """Read the shapes of ``lane_ids`` (internal lanes included) with sumolib."""
        import sumolib

        net = sumolib.net.readNet(str(net_file), withInternal=True)
        starts, dirs, seg_s, base, first, count, scale, speed, length = [], [], [], [], [], [], [], [], []
        cursor = 0.0
        for lane_id in lane_ids:
            lane = net.getLane(lane_id)
            pts = np.asarray(lane.getShape(), dtype=np.float64)[:, :2]
            if len(pts) < 2:
                pts = np.vstack([pts, pts + np.array([1e-6, 0.0])])
            d = np.diff(pts, axis=0)
            seg_len = np.linalg.norm(d, axis=1)
            keep = seg_len > 1e-9
            if not np.any(keep):
                keep[0] = True
                seg_len[0] = 1e-9
                d[0] = [1e-9, 0.0]
            d, seg_len, p0 = d[keep], seg_len[keep], pts[:-1][keep]
            first.append(len(starts) and sum(count))
            count.append(len(d))
            base.append(cursor)
            cum = cursor + np.concatenate([[0.0], np.cumsum(seg_len)[:-1]])
            starts.extend(p0)
            dirs.extend(d / seg_len[:, None])
            seg_s.extend(cum)
            shape_len = float(seg_len.sum())
            lane_len = float(lane.getLength())
            scale.append(shape_len / lane_len if lane_len > 0 else 1.0)
            speed.append(float(lane.getSpeed()))
            length.append(lane_len)
            cursor += shape_len + 1.0  # a gap keeps lanes apart in the global coordinate
        return cls(
            seg_start=np.asarray(starts).reshape(-1, 2),
            seg_dir=np.asarray(dirs).reshape(-1, 2),
            seg_s=np.asarray(seg_s),
            lane_base=np.asarray(base),
            lane_first=np.asarray(first, dtype=np.intp),
            lane_count=np.asarray(count, dtype=np.intp),
            shape_scale=np.asarray(scale),
            speed_limit=np.asarray(speed),
            length=np.asarray(length),
        )

    def locate(self, lane: ArrayLike, lanepos: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Front-bumper positions (n, 2) [m] and unit headings (n, 2) of vehicles on known lanes."""
        lane = np.asarray(lane, dtype=np.intp)
        s_local = np.asarray(lanepos, dtype=np.float64) * self.shape_scale[lane]
        s_global = self.lane_base[lane] + s_local
        k = np.searchsorted(self.seg_s, s_global, side="right") - 1
        k = np.clip(k, self.lane_first[lane], self.lane_first[lane] + self.lane_count[lane] - 1)
        along = (s_global - self.seg_s[k])[:, None]
        return self.seg_start[k] + along * self.seg_dir[k], self.seg_dir[k].copy()

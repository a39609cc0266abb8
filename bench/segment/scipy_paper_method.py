#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper's segmentation (section 2.1) written plainly with numpy and scipy.ndimage: the
baseline that bench_segment_tools times beside segment-pores and segment-aggregates, in the
same run and on the same scan. What a researcher would write in an afternoon, with none of the
tools' refinements (no pore size filter, no restored boundary, no grain split):

  pores       air = gray <= Otsu's split, background = air components touching the scan's
              x or y faces (per slice), pores = the darkest voxels of the specimen, as many as
              the porosity asks;
  aggregates  5^3 standard-deviation filter, threshold at the valley between the two peaks of
              its histogram in the material, components under 1.5 mm removed.

Usage: scipy_paper_method.py SCAN.mhd [POROSITY]. Prints the phase fractions and its own time.
"""
import sys
import time

import numpy as np
from scipy import ndimage


def read_mhd(path):
    header = {}
    with open(path) as f:
        for line in f:
            key, _, value = line.partition("=")
            header[key.strip()] = value.strip()
    nx, ny, nz = (int(v) for v in header["DimSize"].split())
    dtype = {"MET_USHORT": np.uint16, "MET_UCHAR": np.uint8}[header["ElementType"]]
    raw = path.rsplit("/", 1)[0] + "/" + header["ElementDataFile"] if "/" in path \
        else header["ElementDataFile"]
    spacing = float(header["ElementSpacing"].split()[0]) * 1e-3  # mm -> m
    return np.fromfile(raw, dtype=dtype).reshape(nz, ny, nx), spacing


def otsu(values, bins=256):
    hist, edges = np.histogram(values, bins=bins)
    centres = 0.5 * (edges[:-1] + edges[1:])
    w0 = np.cumsum(hist)
    w1 = w0[-1] - w0
    m0 = np.cumsum(hist * centres) / np.maximum(w0, 1)
    m1 = (np.sum(hist * centres) - np.cumsum(hist * centres)) / np.maximum(w1, 1)
    return centres[np.argmax(w0 * w1 * (m0 - m1) ** 2)]


def valley(values, bins=256):
    hist, edges = np.histogram(values, bins=bins, range=(0, np.quantile(values, 0.995)))
    smooth = ndimage.uniform_filter1d(hist.astype(float), 5)
    peaks = [i for i in range(1, bins - 1) if smooth[i] >= smooth[i - 1] and smooth[i] > smooth[i + 1]]
    low, high = sorted(sorted(peaks, key=lambda i: smooth[i])[-2:])
    return edges[low + np.argmin(smooth[low:high + 1])]


def main():
    scan, porosity = sys.argv[1], float(sys.argv[2]) if len(sys.argv) > 2 else 0.035
    start = time.perf_counter()
    gray, voxel = read_mhd(scan)
    air = gray <= otsu(gray[::4, ::4, ::4].ravel())
    background = np.zeros_like(air)
    for z in range(gray.shape[0]):
        labels, _ = ndimage.label(air[z])
        side = np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]]))
        background[z] = np.isin(labels, side[side > 0])
    specimen = ~background
    inside = gray[specimen]
    threshold = np.partition(inside, int(porosity * inside.size))[int(porosity * inside.size)]
    pores = specimen & (gray <= threshold)

    g = gray.astype(np.float32)
    mean = ndimage.uniform_filter(g, 5)
    std = np.sqrt(np.maximum(ndimage.uniform_filter(g * g, 5) - mean * mean, 0))
    material = specimen & ~pores
    aggregates = material & (std <= valley(std[material]))
    labels, count = ndimage.label(aggregates)
    sizes = np.bincount(labels.ravel())
    min_voxels = np.pi / 6 * 1.5e-3 ** 3 / voxel ** 3
    small = sizes < min_voxels
    small[0] = False
    aggregates[small[labels]] = False
    elapsed = time.perf_counter() - start
    total = specimen.sum()
    print(f"scipy paper method: {elapsed:.2f} s, pores {pores.sum() / total:.4f}, aggregates "
          f"{aggregates.sum() / total:.4f} of the specimen, {gray.size / elapsed / 1e6:.1f} Mvox/s")


if __name__ == "__main__":
    main()

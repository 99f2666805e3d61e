"""COCO's uncompressed RLE, decoded independently of Sylva (check_bundle.py, check_batch.py)."""
import numpy as np


def coco_mask(rle):
    """Run lengths down the columns (column-major), the first a run of zeros: the h×w mask,
    or None when the runs do not cover the image exactly."""
    h, w = rle["size"]
    counts = np.asarray(rle["counts"], dtype=np.int64)
    if counts.sum() != h * w or (counts < 0).any():
        return None
    return np.repeat(np.arange(len(counts)) % 2, counts).astype(bool).reshape(w, h).T

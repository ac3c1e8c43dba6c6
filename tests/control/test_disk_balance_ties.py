"""The pruned disk-margin balancing (control/laws/margins._balanced_peaks) where a plain
norm equals the largest balanced one exactly: that frequency must still be balanced, or it
keeps its plain norm, ties the peak and, lying first, takes the reported frequency."""

from __future__ import annotations

import numpy as np

from wheeliso.control.laws.margins import disk_margin_from_sensitivity


def test_a_plain_norm_equal_to_the_balanced_peak_is_balanced():
    # M = S - I/2 at two frequencies, by hand (balancing scales by powers of 2, exact):
    # [[0, 4], [1, 0]]: plain norm 4, balanced [[0, 2], [2, 0]]: 2;
    # [[0, 16], [1, 0]]: plain norm 16, balanced [[0, 4], [4, 0]]: 4.
    # The peak is 4 at the second frequency alone (alpha = 1/4 there); a first frequency
    # left unbalanced would keep 4 and, lying first, be reported.
    half = 0.5 * np.eye(2)
    S = np.array([[[0.0, 4.0], [1.0, 0.0]], [[0.0, 16.0], [1.0, 0.0]]]) + half
    assert disk_margin_from_sensitivity(S.astype(complex)) == (0.25, 1)

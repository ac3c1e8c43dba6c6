"""The design file's mesh bounds (issue 28): ``MAX_FE_ELEMENTS`` is 16 384 beam elements
(about 98 000 dofs, the cost bound the FE stages meet: docs/fe.md, "Where the mesh limits
come from"); ``MAX_ELEMENTS_PER_SEGMENT`` is 32 (accuracy: past it the basis check,
against the model solved accurately, refuses the paper's platform at 40 and 64 elements
per segment; measured in docs/fe.md there). Reading only: no model is built. The counts:
every beam's segments x ``elements_per_segment``.
"""

from __future__ import annotations

import pytest

from long_folds import long_folds
from wheeliso.errors import InputError
from wheeliso.io.designfile.config import parse_design


def test_a_general_platform_up_to_the_element_bound_is_read() -> None:
    # 25 beams x 20 segments x 32 = 16 000 elements (2560 was the bound before)
    design, _ = parse_design(long_folds(25, 20, 32))
    assert design.platform is not None
    assert sum(design.platform.platform.segment_counts()) * 32 == 16000


def test_a_general_platform_past_the_element_bound_is_refused_in_one_line() -> None:
    # 26 x 20 x 32 = 16 640 > 16 384
    with pytest.raises(InputError, match=r"26 beams .* give 16640 beam elements; at most "
                                         r"16384") as exc:
        parse_design(long_folds(26, 20, 32))
    assert "\n" not in str(exc.value)


@pytest.mark.parametrize("eps", [33, 64])
def test_more_elements_per_segment_than_the_accuracy_bound_are_refused(eps: int) -> None:
    # 64, the bound before: the basis check there refuses the paper's platform
    design, _ = parse_design(long_folds(3, 5, 32))
    assert design.platform is not None
    with pytest.raises(InputError, match=r"elements_per_segment.*32.*past 32 round-off "
                                         r"outgrows the basis check's tolerance") as exc:
        parse_design(long_folds(3, 5, eps))
    assert "\n" not in str(exc.value)

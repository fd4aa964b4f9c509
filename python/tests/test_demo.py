"""`python -m limbkin demo` (make demo) runs every worked example and checks it."""

import io

from limbkin import demo


def test_the_demo_checks_every_worked_example() -> None:
    out = io.StringIO()
    demo.run(out)
    text = out.getvalue()
    assert text.rstrip().endswith("all worked examples agree with the slides")
    assert "MISMATCH" not in text
    # the resolved-rate section ran the path with both inverses
    assert "exact inverse: qdot = the slide's formulas" in text
    assert "adaptive damping" in text and text.count(" ok\n") >= 40

# SPDX-License-Identifier: MIT
"""snaketools.can.terminal: the monitor's live view and closing summary, on an
Analyzer fed nothing and on one fed a foreign frame."""
import io
import types

from snaketools.can import analyzer, terminal


def _frame(arb_id, data, ts):
    return types.SimpleNamespace(arbitration_id=arb_id, data=bytes(data), dlc=len(data),
                                 timestamp=ts, is_extended_id=False, is_error_frame=False,
                                 is_remote_frame=False, channel=None)


def test_render_and_summary_of_an_empty_bus():
    an = analyzer.Analyzer()
    text = terminal.render(an, 0.0, "virtual:test")
    assert text.splitlines()[0].startswith("snake_monitor  virtual:test  base 0x100")
    assert "status: (none yet)" in text
    out = io.StringIO()
    terminal.print_summary(an.summary(), out)
    assert "0 frames" in out.getvalue()
    # nothing seen is "no traffic", never "no protocol violations"
    assert "no traffic" in out.getvalue()
    assert "no protocol violations" not in out.getvalue()


def test_summary_names_each_violation():
    an = analyzer.Analyzer()
    an.feed(_frame(0x050, [1, 2, 3], 1.0))            # outside the protocol's IDs
    s = an.summary()
    assert s["unknown_id_frames"] == 1 and not s["ok"]
    out = io.StringIO()
    terminal.print_summary(s, out)
    text = out.getvalue()
    assert "VIOLATION unknown_id_frames: 1" in text
    assert analyzer.VIOLATIONS["unknown_id_frames"] in text
    assert "unknown IDs: " in terminal.render(an, 1.0, "virtual:test")

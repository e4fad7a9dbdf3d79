"""A chronicle's witness in the belief base reads as the chronicle is written."""

from ddp.beliefbase.records import gestalt_texts
from ddp.recognizer.language import parse_text

TEXT = """\
chronicle E
  points a < t
  [a, t] hi(Z), no rise(X)
  [a, t] rise(X) or lo(Y)
end
"""


def test_absences_and_alternatives_are_shown_as_written():
    (chronicle,) = parse_text(TEXT)
    assert sorted(gestalt_texts(chronicle)) == [
        "[a, t] hi(Z), no rise(X)",
        "[a, t] rise(X) or lo(Y)",
    ]

"""``ddp check`` on PDDL files: domains, problems (with the domain beside them), errors."""

from __future__ import annotations

from cases import OFFICE_DOMAIN, office_problem_file

from ddp.cli import main


def test_domain_and_problem_are_ok(capsys):
    problem = office_problem_file(5)
    assert main(["check", str(OFFICE_DOMAIN), str(problem)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith(f"{OFFICE_DOMAIN}: ok (PDDL domain office")
    assert out[1].startswith(f"{problem}: ok (PDDL problem")


def test_malformed_domain_exits_2_with_position(capsys, tmp_path):
    domain = tmp_path / "domain.pddl"
    domain.write_text("(define (domain d)\n  (:predicates (p))\n  (:action a :parameters ()\n")
    assert main(["check", str(domain)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{domain}:") and err.split(":")[1].isdigit()
    assert "Traceback" not in err


def test_problem_with_unknown_object_in_init_is_rejected(capsys, tmp_path):
    (tmp_path / "domain.pddl").write_text(OFFICE_DOMAIN.read_text())
    problem = tmp_path / "p.pddl"
    text = office_problem_file(2).read_text()
    problem.write_text(text.replace("(:init", "(:init (in-room nowhere)", 1))
    assert main(["check", str(problem)]) == 2
    assert capsys.readouterr().err.startswith(f"{problem}:")

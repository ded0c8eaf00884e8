"""``motor design`` burn-rate options: ``--burn-rate-a`` with a unit (a bare number in
m/(s*Pa^n), openMotor's convention) or ``--burn-rate`` as a rate at a reference pressure;
conversions to SI, the law handed to the solid design, and one-line errors."""

from __future__ import annotations

import pytest

from cli_stderr import stderr_lines
from hylaunch.cli import main
from hylaunch.cli.options import parse_burn_rate_a, parse_burn_rate_at
from hylaunch.errors import InputError
from hylaunch.units import BAR, PSI

N = 0.35
BASE = ["motor", "design", "--propellant", "ap-htpb-al", "--thrust", "5 kN", "--burn-time",
        "8 s", "--pc", "5 MPa", "--eps", "8", "--ambient", "sea-level"]  # fmt: skip


@pytest.mark.parametrize(
    ("text", "a_si"),
    [
        ("3.7e-5", 3.7e-5),  # bare: SI
        ("3.7e-5 m/(s*Pa^n)", 3.7e-5),
        ("1.33 mm/(s*MPa^n)", 1.33e-3 / 1e6**N),
        ("1.33 mm/s/MPa^0.35", 1.33e-3 / 1e6**N),
        ("1.33 mm s^-1 MPa^-n", 1.33e-3 / 1e6**N),
        ("0.03 in/(s*psi^n)", 0.03 * 0.0254 / PSI**N),
        ("0.5 cm/(s*bar^n)", 0.5e-2 / BAR**N),
    ],
)
def test_coefficient_units_convert_to_si(text, a_si):
    # Closed form: r [L/s] = a (p / P)^n  =>  a_SI = a L / P^n (exact unit factors; the
    # tolerance is the rounding of the power).
    assert parse_burn_rate_a(text, N) == pytest.approx(a_si, rel=1e-14)


@pytest.mark.parametrize(
    ("text", "r_m_s", "p_pa"),
    [("7 mm/s at 70 bar", 7e-3, 70 * BAR), ("0.4 in/s @ 1000 psi", 0.4 * 0.0254, 1000 * PSI)],
)
def test_rate_at_a_pressure_gives_that_rate_back(text, r_m_s, p_pa):
    # Closed form: a = r_ref / p_ref^n, so a p_ref^n is the rate given.
    a = parse_burn_rate_at(text, N)
    assert a * p_pa**N == pytest.approx(r_m_s, rel=1e-14)


def test_the_two_forms_agree():
    # Invariant: the same propellant given as a coefficient or as a rate at 1 MPa.
    assert parse_burn_rate_at("1.33 mm/s at 1 MPa", N) == pytest.approx(
        parse_burn_rate_a("1.33 mm/(s*MPa^n)", N), rel=1e-14
    )


@pytest.mark.parametrize(
    ("fn", "text", "fragment"),
    [
        (parse_burn_rate_a, "1 mm/(s*MPa^0.5)", "exponent 0.5 is not --burn-rate-n"),
        (parse_burn_rate_a, "1 kg/(s*Pa^n)", "unknown length unit 'kg'"),
        (parse_burn_rate_a, "1 mm/(s*xPa^n)", "unknown pressure unit 'xPa'"),
        (parse_burn_rate_a, "1 N", "not a length/(s*pressure^n)"),
        (parse_burn_rate_a, "-1e-5", "finite and > 0"),
        (parse_burn_rate_at, "7 mm/s", "at a pressure"),
        (parse_burn_rate_at, "7 mm/s at 70 bor", "'7 mm/s at 70 bor'"),
        (parse_burn_rate_at, "0 mm/s at 70 bar", "> 0"),
    ],
)
def test_wrong_units_are_one_line_errors(fn, text, fragment):
    with pytest.raises(InputError) as exc:
        fn(text, N)
    assert fragment in str(exc.value) and "\n" not in str(exc.value)


def test_design_gets_the_law_from_either_option(monkeypatch, capsys):
    # Regression of the wiring: both options hand design_solid the same a [m/(s*Pa^n)] and
    # the n of --burn-rate-n.
    import hylaunch.propulsion.solid_design as sd

    seen = []

    def capture(propellant, thrust_N, burn_time_s, pc_Pa, law, **kw):
        seen.append((law.a, law.n))
        raise InputError("stop here")

    monkeypatch.setattr(sd, "design_solid", capture)
    for opt in (["--burn-rate", "7 mm/s at 70 bar"], ["--burn-rate-a", str(7e-3 / 7e6**0.4)]):
        assert main([*BASE, *opt, "--burn-rate-n", "0.4"]) == 2
    capsys.readouterr()
    assert seen[0][1] == seen[1][1] == 0.4
    assert seen[0][0] == pytest.approx(seen[1][0], rel=1e-14)


@pytest.mark.parametrize(
    ("extra", "fragments"),
    [
        ([], ["--burn-rate-a", "--burn-rate "]),
        (["--burn-rate-a", "1e-5", "--burn-rate", "7 mm/s at 70 bar"], ["not both"]),
        (["--burn-rate", "700 mm/s at 1 bar"], ["--burn-rate = '700 mm/s at 1 bar'", "mm/s"]),
        (["--burn-rate-a", "1e-12"], ["--burn-rate-a = '1e-12' m/(s*Pa^n)", "[0.1, 300] mm/s"]),
        (["--burn-rate-a", "1 kg/s"], ["--burn-rate-a", "'1 kg/s'"]),
        (["--burn-rate-a", "1e-5", "--burn-rate-n", "1.2"], ["--burn-rate-n = 1.2", "[0, 1)"]),
    ],
)
def test_bad_burn_rate_is_exit_2_and_nothing_written(tmp_path, capsys, extra, fragments):
    # Robustness: one line naming the option, no file written.
    out = tmp_path / "m.toml"
    code = main([*BASE, *extra, "--write", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and len(stderr_lines(err)) == 1, err
    for f in fragments:
        assert f in err, (f, err)
    assert not out.exists()


def test_hybrid_refuses_a_solid_burn_rate(capsys):
    code = main(["motor", "design", "--fuel", "paraffin", "--oxidizer", "n2o", "--thrust",
                 "2 kN", "--burn-time", "5 s", "--eps", "8", "--burn-rate-a", "1e-5"])  # fmt: skip
    assert code == 2 and "for a solid" in capsys.readouterr().err


def test_help_names_the_units(capsys):
    assert main(["motor", "design", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    for fragment in ("m/(s*Pa^n) (default, as openMotor)", "mm/(s*MPa^n)", "'7 mm/s at 70 bar'"):
        assert fragment in text, fragment

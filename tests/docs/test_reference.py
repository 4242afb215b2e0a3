"""The manual's reference against the code: it is current, and it covers every key the readers read,
every metric ftlab writes and every command and option the CLI takes. The counts come from the
source and from the programs' own outputs, not from the generator."""
import json
import os
import re
import subprocess
import sys

import pytest

SRC = os.environ["FTLAB_SOURCE_DIR"]
BUILD = os.environ["FTLAB_BUILD_DIR"]
FTLAB = os.path.join(BUILD, "ftlab")


def page(name):
    with open(os.path.join(SRC, "docs", "reference", name), encoding="utf-8") as f:
        return f.read()


def documented_keys(text):
    """Key names of the reference's tables: `name` and `name` / `name_deg` in the first column."""
    keys = set()
    for line in text.splitlines():
        if line.startswith("| `"):
            keys.update(re.findall(r"`([a-z_0-9]+)`", line.split(" | ")[0]))
    return keys


def read_keys(paths):
    """Every key name a reader reads, from the source: the literal passed to a MapReader accessor,
    to a helper that reads a key of a map (ReadAngles6(r, "q", ...), six(f, "coulomb", ...)), or
    named in a table of keys ({"resistance", &MotorParams::resistance})."""
    accessor = re.compile(r'\.(?:Number|Integer|Bool|String|Vector|StringList|Map|MapList|Raw|Has|'
                          r'IsMap|Fail)\(\s*"([a-z_0-9]+)"')
    helper = re.compile(r'\b(?:Read[A-Z]\w*|six|AxisKey|MetricList)\(\w+, "([a-z_0-9]+)"')
    table = re.compile(r'\{"([a-z_0-9]+)", &\w+::')
    # A built-in law's declared parameters (control/builtin_laws.cc), its gains:
    # Number<P>("bandwidth", ...), Flag<P>(...), Joints<P>(...), a PID's group + ".kp".
    law = re.compile(r'\b(?:Number|Flag|Joints)<\w+>\(\s*(?:group \+ )?"\.?([a-z_0-9]+)"')
    keys = set()
    for p in paths:
        with open(os.path.join(SRC, p), encoding="utf-8") as f:
            text = f.read()
        for rx in (accessor, helper, table, law):
            keys.update(rx.findall(text))
    return keys


def part_sources():
    """The phase kinds' and the operations' parts' sources (src/ops/<kind or part>/*.cc): each reads
    its own keys, and a part declares its own metrics."""
    ops = os.path.join(SRC, "src", "ops")
    return sorted(os.path.join("src", "ops", d, f) for d in os.listdir(ops)
                  if os.path.isdir(os.path.join(ops, d))
                  for f in os.listdir(os.path.join(ops, d)) if f.endswith(".cc"))


def part_metric_names():
    """The names of the metrics the parts declare: the PartMetricInfo entries {"name", "unit", ...}."""
    names = []
    for p in part_sources():
        with open(os.path.join(SRC, p), encoding="utf-8") as f:
            names += re.findall(r'^\s+\{"([a-zA-Z_0-9]+)", "[^"]*", "[^"]*",\s*$', f.read(), re.M)
    return names


def test_the_reference_is_what_the_code_gives_now():
    out = subprocess.run([sys.executable, os.path.join(SRC, "scripts", "make_reference.py"),
                          "--build", BUILD, "--check"], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


def test_every_key_a_scenario_reader_reads_is_in_the_reference():
    code = read_keys(["src/scenario/scenario.cc", "src/ops/targets.cc",
                      "src/scenario/read_phase.cc", "src/scenario/read_plant.cc",
                      "src/control/builtin_laws.cc"] + part_sources())
    # The degrees twins are read as key + "_deg".
    code |= {k + "_deg" for k in ("q", "target_q", "seed")}
    documented = documented_keys(page("scenario.md"))
    assert len(code) > 150, sorted(code)
    assert sorted(code - documented) == []


def test_every_key_a_study_reader_reads_is_in_the_reference():
    code = read_keys(["src/study/study.cc", "src/study/study_read.cc"])
    # The axis keys a figure names by its kind (a const char* chosen at run time).
    code |= {"radius", "angle", "x", "y"}
    documented = documented_keys(page("study.md"))
    assert len(code) > 25, sorted(code)
    assert sorted(code - documented) == []


def test_every_metric_id_and_every_metric_a_run_writes_is_in_the_reference(tmp_path):
    with open(os.path.join(SRC, "src", "metrics", "metric_names.h"), encoding="utf-8") as f:
        header = f.read()
    enum = header[header.index("enum class MetricId"):header.index("kCount")]
    ids = re.findall(r"^\s+k[A-Z]\w+,", enum, re.M)
    rows = [l for l in page("metrics.md").splitlines() if l.startswith("| `")]
    parts = part_metric_names()
    assert len(parts) >= 3, parts
    assert len(rows) == len(ids) + len(parts) > 60
    documented = {re.match(r"\| `([a-zA-Z_0-9]+)`", l).group(1) for l in rows}
    assert set(parts) <= documented
    written = set()
    for scenario in ("scenarios/hold.yaml", "scenarios/fig4_force.yaml", "scenarios/screw.yaml",
                     "examples/scenarios/follow_line_program.yaml"):
        out = tmp_path / os.path.basename(scenario)
        subprocess.run([FTLAB, "run", os.path.join(SRC, scenario), "--out", str(out)],
                       check=True, capture_output=True, cwd=SRC,
                       env=dict(os.environ, FTLAB_LAW_PATH=os.path.join(BUILD, "laws")))
        metrics = json.loads((out / "metrics.json").read_text())["metrics"]
        written |= {k for k, v in metrics.items() if v is None or isinstance(v, (int, float))}
    # The per-joint and per-axis entries (drive peaks, settling_time_xyz_s: null in these runs)
    # are not scalar metrics; docs/metrics.md lists them.
    with open(os.path.join(SRC, "docs", "metrics.md"), encoding="utf-8") as f:
        others = {n for l in f if l.startswith("| `") for n in re.findall(r"`([a-zA-Z_0-9]+)`",
                                                                        l.split(" | ")[0])}
    assert sorted(written - documented - others) == []
    assert others.isdisjoint(documented)


def subcommands():
    top = subprocess.run([FTLAB, "--help"], capture_output=True, text=True, check=True).stdout
    section = top[top.index("Subcommands:"):]
    return re.findall(r"^  (\w+) ", section, re.M)


@pytest.mark.parametrize("command", ["run", "render", "validate", "orient", "ik", "check", "sweep",
                                     "study", "tune"])
def test_every_command_and_every_option_is_in_the_reference(command):
    text = page("commands.md")
    assert command in subcommands()
    assert f"## `ftlab {command}`" in text
    section = text[text.index(f"## `ftlab {command}`"):]
    section = section[:section.find("\n## ", 3)] if "\n## " in section[3:] else section
    help_text = subprocess.run([FTLAB, command, "--help"], capture_output=True, text=True,
                               check=True).stdout
    options = set(re.findall(r"(--[a-z][a-z0-9-]*)", help_text))
    assert len(options) >= 2
    assert sorted(o for o in options if o not in section) == []


def test_the_reference_lists_no_command_the_cli_lacks():
    documented = re.findall(r"^## `ftlab (\w+)`", page("commands.md"), re.M)
    assert sorted(documented) == sorted(subcommands())


def test_the_manual_builds_strictly(tmp_path):
    out = subprocess.run(["mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
                         cwd=SRC, capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert (tmp_path / "site" / "reference" / "scenario" / "index.html").exists()

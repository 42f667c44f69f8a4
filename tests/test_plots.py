"""plotstat.py and plotave.py on files written by hand: PNGs without a display, the .st file."""
import numpy as np

from conftest import run_script


def write_stats(folder, seed, rows):
    np.save(folder / f"statS{seed}.npy", np.asarray(rows, dtype=np.float64).ravel())


def test_plotstat_one_file_and_all_files_save_pngs(tmp_path):
    write_stats(tmp_path, 1, [[100, 1, 0.5, 0, 0, 0], [200, 2, 1.5, 0, 0, 0]])
    write_stats(tmp_path, 2, [[100, 3, 2.5, 0, 0, 0]])
    one = run_script("plotstat.py", ["statS1.npy"], str(tmp_path))
    assert one.returncode == 0, one.stderr
    assert (tmp_path / "statS1.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    every = run_script("plotstat.py", [], str(tmp_path))
    assert every.returncode == 0, every.stderr
    assert (tmp_path / "statS.png").exists()
    again = run_script("plotstat.py", [], str(tmp_path))   # its own PNG must not be read back
    assert again.returncode == 0, again.stderr


def test_plotstat_errors_are_one_line(tmp_path):
    result = run_script("plotstat.py", [], str(tmp_path))
    assert result.returncode == 2 and "no statS" in result.stderr
    np.save(tmp_path / "statS9.npy", np.zeros(7))
    result = run_script("plotstat.py", ["statS9.npy"], str(tmp_path))
    assert result.returncode == 2 and "multiple of 6" in result.stderr and "Traceback" not in result.stderr


def test_plotave_averages_bestgfit_and_writes_st_file(tmp_path):
    folder = tmp_path / "xdemo"
    folder.mkdir()
    for seed, value in ((1, 10.0), (2, 20.0), (3, 60.0)):
        (folder / f"S{seed}.fit").write_text(
            f"Seed {seed} gen 5 eval 100 bestfit 1.00 bestgfit {value:.2f} centroid 0.00\n")
    result = run_script("plotave.py", [], str(folder))
    assert result.returncode == 0, result.stderr
    # mean 30, population std sqrt(((20)^2 + 10^2 + 30^2)/3) = 21.60
    assert "Average Generalization: 30.00 +-21.60 (3 S*.fit files)" in result.stdout
    assert (folder / "xdemo.st").read_text().split() == ["10.000000", "20.000000", "60.000000"]


def test_plotstat_passed_prints_the_steps_at_which_bestgfit_first_reached_each_level(tmp_path):
    write_stats(tmp_path, 1, [[1e6, 9, -5, 0, 0, 0], [2.5e6, 9, 120, 0, 0, 0], [4e6, 9, 480, 0, 0, 0]])
    write_stats(tmp_path, 2, [[3e6, 9, 500, 0, 0, 0]])
    write_stats(tmp_path, 10, [[2e6, 9, -9, 0, 0, 0]])
    result = run_script("plotstat.py", ["--passed", "-5,100,500"], str(tmp_path))
    assert result.returncode == 0, result.stderr
    header, one, two, ten = result.stdout.splitlines()   # in seed order, 2 before 10
    assert header.split()[-3:] == ["-5", "100", "500"]
    assert one.split() == ["statS1.npy", "1.00", "M", "2.50", "M", "never"]
    assert two.split() == ["statS2.npy", "3.00", "M", "3.00", "M", "3.00", "M"]
    assert ten.split() == ["statS10.npy", "never", "never", "never"]
    assert not list(tmp_path.glob("*.png"))
    bad = run_script("plotstat.py", ["--passed", "5x0"], str(tmp_path))
    assert bad.returncode == 2 and "separated by commas" in bad.stderr and "Traceback" not in bad.stderr


def test_plotstat_at_prints_the_first_generation_that_ended_at_or_after_each_step_count(tmp_path):
    write_stats(tmp_path, 3, [[0.9e6, 9, 10, 5, 7, 0], [2e6, 9, 20.24, 6.5, 8.04, 0], [3.1e6, 9, 30, 7, 9, 0]])
    result = run_script("plotstat.py", ["--at", "1,2,3,4"], str(tmp_path))
    assert result.returncode == 0, result.stderr
    title, header, *rows = result.stdout.splitlines()
    assert title.startswith("statS3.npy") and header.split() == ["M", "steps", "steps", "bestgfit", "mean", "centroid"]
    assert [row.split() for row in rows] == [
        ["1", "2,000,000", "20.2", "6.5", "8.0"],   # 0.9 M is before 1 M: the next row counts
        ["2", "2,000,000", "20.2", "6.5", "8.0"],   # exactly at 2 M
        ["3", "3,100,000", "30.0", "7.0", "9.0"],
        ["4", "(stopped", "at", "3.10", "M)"]]
    assert not list(tmp_path.glob("*.png"))
    write_stats(tmp_path, 4, [])
    empty = run_script("plotstat.py", ["--at", "1", "statS4.npy"], str(tmp_path))
    assert empty.returncode == 0 and empty.stdout.splitlines()[-1].split() == ["1", "(no", "generation)"]
    bad = run_script("plotstat.py", ["--at", "1,,2"], str(tmp_path))
    assert bad.returncode == 2 and "--at wants numbers" in bad.stderr and "Traceback" not in bad.stderr
    for nonsense in ("nan", "1,inf"):
        bad = run_script("plotstat.py", ["--at", nonsense, "statS4.npy"], str(tmp_path))
        assert bad.returncode == 2 and bad.stderr.strip().splitlines() == [
            f"plotstat.py: error: --at wants numbers separated by commas, like 1,10,50 (millions of steps), "
            f"not {nonsense!r}"]


def test_plotstat_tables_add_the_minutes_of_the_csv_seconds_column(tmp_path):
    rows = [[0.9e6, 9, 10, 5, 7, 0], [2e6, 9, 20.24, 6.5, 8.04, 0], [3.1e6, 9, 30, 7, 9, 0]]
    write_stats(tmp_path, 3, rows)
    lines = [f"{g + 1},{','.join(str(x) for x in row)},{seconds}"
             for g, (row, seconds) in enumerate(zip(rows, (30, 96, 150), strict=True))]
    (tmp_path / "statS3.csv").write_text("generation,steps,bestfit,bestgfit,avg,centroid,bestsam,seconds\n"
                                         + "\n".join(lines) + "\n")
    at = run_script("plotstat.py", ["--at", "1,3", "statS3.npy"], str(tmp_path))
    assert at.returncode == 0, at.stderr
    _, header, *printed = at.stdout.splitlines()
    assert header.split()[-1] == "minutes"
    assert [line.split()[-1] for line in printed] == ["1.6", "2.5"]    # 96 s and 150 s
    passed = run_script("plotstat.py", ["--passed", "15,30,99", "statS3.npy"], str(tmp_path))
    assert passed.returncode == 0, passed.stderr
    assert passed.stdout.splitlines()[2].split() == ["minutes", "1.6", "2.5"]   # 99 never reached: blank
    # a CSV of an older es.py, without the column: the tables as before
    (tmp_path / "statS3.csv").write_text("generation,steps,bestfit,bestgfit,avg,centroid,bestsam\n")
    assert "minutes" not in run_script("plotstat.py", ["--at", "1", "statS3.npy"], str(tmp_path)).stdout


def test_a_checkpoint_without_times_resumes_with_nan_for_its_generations():
    import math

    from evorobotpy.runs import times_of
    assert all(math.isnan(s) for s in times_of({}, 3)) and len(times_of({}, 3)) == 3
    assert times_of({"seconds": np.array([1.5, 2.5])}, 2) == [1.5, 2.5]

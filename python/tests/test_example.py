"""examples/figure5.py writes the paper's Fig. 5 as a PNG and prints the Table 2 row."""
import subprocess
import sys


def test_figure5(repo, tmp_path, cli):
    out = tmp_path / "fig5.png"
    p = subprocess.run([sys.executable, str(repo / "python/examples/figure5.py"), "--out", str(out),
                        "--points", "121"], capture_output=True, text=True, timeout=300, check=False)
    assert p.returncode == 0, p.stderr
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20000
    j = cli.run("sweep", "--preset", "paper-4x4", "--case", "III", "--points", 121, "--json")
    o = j["optimum"]
    assert (f"Case III: eta_max = {o['eta_vmp']:.6f} at u1 = {o['u1']:.6f}, u2 = {o['u2']:.6f}"
            in p.stdout)
    zeros = sorted(z["u"] for z in cli.run("sweep", "--case", "I", "--points", 121, "--json")
                   ["zero_force"])
    assert f"Case I: zero-force ratios {zeros[0]:.3f} and {zeros[1]:.3f}" in p.stdout
    assert f"wrote {out}" in p.stdout

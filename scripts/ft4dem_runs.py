"""What the scripts that drive many `ft4dem run`s share (scripts/validate, scripts/shear_cohesion):
the binary's hash, one run with its reuse stamp, and the mean and standard deviation."""
import hashlib
import math
import os
import subprocess
import time


def sha256(path):
    """The SHA-256 of a file (the ft4dem binary: a run is reused only by the same binary)."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def run_config(exe, exe_hash, folder, text):
    """`ft4dem run` of configuration `text` in `folder` (config.toml, the outputs, run.log), one
    thread. A finished run of the same binary and configuration (its stamp) is reused.
    Returns (exit status, "reused" or the wall time)."""
    os.makedirs(folder, exist_ok=True)
    cfg = os.path.join(folder, "config.toml")
    stamp = hashlib.sha256((exe_hash + text).encode()).hexdigest()
    stamp_file = os.path.join(folder, "stamp")
    if (os.path.exists(os.path.join(folder, "summary.json")) and os.path.exists(stamp_file)
            and open(stamp_file).read() == stamp):
        return 0, "reused"
    with open(cfg, "w") as f:
        f.write(text)
    if os.path.exists(stamp_file):
        os.remove(stamp_file)
    t0 = time.time()
    p = subprocess.run([exe, "run", cfg, "--out", folder, "--threads", "1", "--quiet"],
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    with open(os.path.join(folder, "run.log"), "w") as f:
        f.write(p.stdout)
    if p.returncode == 0:
        with open(stamp_file, "w") as f:
            f.write(stamp)
    return p.returncode, f"{time.time() - t0:.0f} s"


def mean_sd(v):
    """Mean and sample standard deviation (NaN for one value)."""
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else float("nan")
    return m, sd

"""What a benchmark records of the machine it ran on (shared by the bench scripts)."""

import platform
import subprocess


def cpu_model() -> str:
    """The CPU's model name (``lscpu``'s), or ``platform.processor()`` without lscpu."""
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout.splitlines():
            if line.startswith("Model name:"):
                return line.split(":", 1)[1].strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    return platform.processor()

"""How much must a crutch push when the stance hip abductors are paralysed? (thesis fig. 4.18)

Run: python python/examples/crutch.py   (plots with matplotlib if installed, else prints)
"""
import numpy as np

from gait_dyn import gait

study = gait.InverseStudy()  # the thesis skeleton driven by the normal-gait stride
cases = {f"{np.degrees(b):.0f}°": study.crutch_force_needed(beta=b) for b in (0.0, 0.2, 0.4)}
try:
    import matplotlib.pyplot as plt

    for label, c in cases.items():
        plt.plot(c["t"], c["cf_percent_bw"], label=f"crutch at {label}")
    plt.xlabel("time in single support [s]"), plt.ylabel("crutch force [% body weight]")
    plt.legend(), plt.title("Crutch force that replaces the hip abductors")
    plt.savefig("crutch_force.png"), print("wrote crutch_force.png"), plt.show()
except ImportError:
    print("angle  mean %BW  peak %BW  mean N")
    for label, c in cases.items():
        print(f"{label:>5}  {c['mean_percent_bw']:7.1f}  {c['peak_percent_bw']:8.1f}"
              f"  {np.mean(c['cf_newton']):6.0f}")

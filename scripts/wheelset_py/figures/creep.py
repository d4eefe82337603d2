"""Force-creepage curves of the creep laws."""
import matplotlib.ticker

# (sweep, creepage column, force column, x label, y label, title) of each panel
PANELS = (("xi", "xi", "Fx", "xi [-]", "Fx [kN]", "longitudinal creepage"),
          ("eta", "eta", "Fy", "eta [-]", "Fy [kN]", "lateral creepage"),
          ("spin", "spin", "Fy", "spin [1/m]", "Fy [kN]", "spin creepage (lateral force)"))


def creep_curves(axes, sweeps, title):
    """One panel per sweep of PANELS (axes: three Axes); sweeps: {sweep: [(law, columns of the sweep's CSV)]}."""
    for ax, (key, x, y, xlabel, ylabel, panel_title) in zip(axes, PANELS):
        for law, d in sweeps.get(key, []):
            ax.plot(d[x], d[y] / 1e3, label=law)
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(5))
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(panel_title)
        ax.grid(True, alpha=0.3)
        ax.legend()
    axes[0].figure.suptitle(title)

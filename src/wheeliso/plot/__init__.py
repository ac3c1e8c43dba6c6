"""Figures. matplotlib is imported only when a function here is called.

Every function takes ``ax=`` (a new figure is made when it is ``None``) and returns the
axes it drew on; nothing here changes global matplotlib state.
"""

from wheeliso.plot.campbell import plot_campbell
from wheeliso.plot.response import plot_transmission

__all__ = ["plot_campbell", "plot_transmission"]

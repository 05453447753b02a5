"""Array types shared by every layer."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

#: A float vector (one value per joint) or an array indexed [step, joint].
Vector = NDArray[np.float64]
#: A boolean vector (one flag per joint).
Mask = NDArray[np.bool_]

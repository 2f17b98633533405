"""Physical quantum links: fiber, detectors and photons; the key rate each link makes. No ROS, seeded.

- :mod:`.model`: :class:`LinkModel` (transmittance, delay, gains and error rates per intensity);
- :mod:`.profiles`: named hardware profiles of ``data/params/link-profiles.yaml``;
- :mod:`.keyrate`: asymptotic decoy-state BB84 (GLLP; infinite, or vacuum + weak decoys), optimal signal,
  maximum distance;
- :mod:`.finite_key`: the finite-key bound of Lim et al. (2014) for a block of N pulses;
- :mod:`.block`: block-level simulation of one block (drawn counts, Cascade leakage, finite-key length);
- :mod:`.block_messages`: the classical messages of a block's post-processing and their lengths (what the
  one-time-pad mode authenticates);
- :mod:`.cascade_leak`: the project's Cascade measured on sampled sub-blocks;
- :mod:`.arrivals`: the QSDC data copies on a lossy link (heralds, states, shots);
- :mod:`.perpulse`: the per-pulse BB84 exchange driven through a lossy link;
- :mod:`.bench`: CPU cost of both paths.
"""

from .arrivals import CopyArrival, copy_arrival, expected_copy, sample_pair
from .block import BlockResult, block_rng, simulate_block
from .finite_key import FiniteKeyParameters, finite_key_rate
from .keyrate import asymptotic_max_distance, asymptotic_rate, optimal_signal
from .model import IDEAL, Intensities, LinkModel
from .profiles import LinkProfile, load_profile, load_profiles

__all__ = [
           "IDEAL",
           "BlockResult",
           "CopyArrival",
           "FiniteKeyParameters",
           "Intensities",
           "LinkModel",
           "LinkProfile",
           "asymptotic_max_distance",
           "asymptotic_rate",
           "block_rng",
           "copy_arrival",
           "expected_copy",
           "finite_key_rate",
           "load_profile",
           "load_profiles",
           "optimal_signal",
           "sample_pair",
           "simulate_block",
]

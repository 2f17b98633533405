"""The one-time-pad key mode (``key_mode = otp``): key pools, the pads a step takes, Wegman-Carter tags. No ROS.

Every key bit of a link is taken once from the link's pool, refilled by the link's
BB84 in simulated time; nothing rests on a hash function (docs/keys.md).

- :mod:`.pool`: :class:`KeyPool`, the FIFO of bits of one directed link (pre-shared block 0, then BB84 blocks
  as :class:`Refill`), with the ledger of every take; it pays the tags of a block's messages before the block's
  key comes in;
- :mod:`.supply`: the BB84 blocks that refill a link's pool (block-level or per-pulse), from the link models,
  with a Wegman-Carter tag charged for every classical message of their post-processing;
- :mod:`.layout`: what one step takes (:class:`OtpLayout`: check decision, check theta, phase key, tag pad) and
  so the bits per step; the theta grid;
- :mod:`.stream`: :class:`OtpStream`, one end's draws of a link per step, or starved;
- :mod:`.wegman_carter`: the polynomial hash, its one-time-padded tag, and :class:`WegmanCarterTags`, the
  packet tags of a DER's links;
- :mod:`.keyring`: :class:`OtpLinkKeys`, a DER's pools and streams, and :func:`otp_link_keys`, built from a
  scenario;
- :mod:`.relay`: key relay through trusted DERs (``key_relay = on``): :class:`RelayPlan`, every link's pool and
  draws in step order with the relays, built once per process by :func:`relay_plan`; :func:`trusted_ders`;
- :mod:`.summary`: what the pools of a run did (``key_pools``, ``key_pool_sizes``, ``key_relay``);
- :mod:`.consumption`: what a link spends against what each hardware profile makes (``qsdc link
  --consumption``).

The controller builds a DER's keys with :func:`otp_link_keys` and draws from their streams as from the stream
mode's keys; the DER node signs and checks its packets with :meth:`OtpLinkKeys.tag_keystore`; the engines
write :func:`run_pools` or :func:`scenario_pools`.
"""

from .keyring import OtpLinkKeys, otp_link_keys
from .layout import OtpLayout, copies_per_step, grid_theta
from .pool import KeyPool, Refill
from .relay import RelayPlan, relay_plan, trusted_ders
from .stream import OtpStream
from .summary import run_pools, scenario_pools
from .wegman_carter import WegmanCarterTags

__all__ = ["KeyPool", "OtpLayout", "OtpLinkKeys", "OtpStream", "Refill", "RelayPlan", "WegmanCarterTags",
           "copies_per_step", "grid_theta", "otp_link_keys", "relay_plan", "run_pools", "scenario_pools",
           "trusted_ders"]

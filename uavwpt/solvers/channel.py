"""The channel and energy model of docs/model.md, vectorised over numpy arrays."""

from __future__ import annotations

import numpy as np

from ..schema.params import BITS_PER_MB, ChannelParams, Params


def elevation_deg(horizontal_m: np.ndarray, altitude_m: float) -> np.ndarray:
    """Elevation angle from IoTD to UAV, in degrees."""
    return np.degrees(np.arctan2(altitude_m, np.asarray(horizontal_m, dtype=float)))


def los_probability(horizontal_m: np.ndarray, altitude_m: float, ch: ChannelParams) -> np.ndarray:
    theta = elevation_deg(horizontal_m, altitude_m)
    p = ch.b3 + ch.b4 / (1.0 + np.exp(-(ch.b1 + ch.b2 * theta)))
    return np.clip(p, 0.0, 1.0)


def expected_gain(horizontal_m: np.ndarray, params: Params) -> np.ndarray:
    """h = p beta0 d^-aL + (1-p) mu beta0 d^-aN, with d the 3-D distance."""
    ch, alt = params.channel, params.uav.altitude_m
    horizontal_m = np.asarray(horizontal_m, dtype=float)
    d = np.sqrt(horizontal_m**2 + alt**2)
    p = los_probability(horizontal_m, alt, ch)
    return ch.beta0 * (p * d**-ch.alpha_los + (1.0 - p) * ch.nlos_attenuation * d**-ch.alpha_nlos)


def received_power_w(gain: np.ndarray, params: Params) -> np.ndarray:
    return np.asarray(gain) * params.uav.transmit_power_w


def harvested_energy_j(
    gain: np.ndarray, charge_s: np.ndarray | float, params: Params
) -> np.ndarray:
    """E_i = eta h_i P^T T^E."""
    return params.channel.harvest_efficiency * received_power_w(gain, params) * charge_s


def upload_rate_bps(
    gain: np.ndarray, energy_j: np.ndarray, collect_s: np.ndarray, params: Params
) -> np.ndarray:
    """B log2(1 + h E / (sigma^2 T^C)): the IoTD spends E evenly over T^C."""
    ch = params.channel
    snr = np.asarray(gain) * energy_j / (ch.noise_w * np.asarray(collect_s))
    return ch.bandwidth_hz * np.log2(1.0 + snr)


def hover_energy_j(charge_s: np.ndarray, max_collect_s: np.ndarray, params: Params) -> np.ndarray:
    """e_k = (P^H + P^T) T^E + P^H max T^C."""
    u = params.uav
    return (u.hover_power_w + u.transmit_power_w) * charge_s + u.hover_power_w * max_collect_s


def hover_parts_j(
    charge_s: np.ndarray, max_collect_s: np.ndarray, params: Params
) -> tuple[np.ndarray, np.ndarray]:
    """(hover, transfer) parts of e_k: P^H (T^E + max T^C) and P^T T^E."""
    u = params.uav
    hover = u.hover_power_w * (np.asarray(charge_s) + np.asarray(max_collect_s))
    return hover, u.transmit_power_w * np.asarray(charge_s)


def flight_energy_j(length_m: np.ndarray | float, params: Params) -> np.ndarray:
    return np.asarray(length_m) * params.uav.flight_j_per_m


def mb_to_bits(data_mb: np.ndarray) -> np.ndarray:
    return np.asarray(data_mb, dtype=float) * BITS_PER_MB

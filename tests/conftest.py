"""Shared fixtures: small worlds and fast configurations."""

from __future__ import annotations

import pytest

from rbfnav import Circle, Config, Polygon, Rectangle, World


@pytest.fixture
def empty_world() -> World:
    return World((0.0, 0.0, 6.0, 4.0), (5.0, 2.0), 0.3, name="empty")


@pytest.fixture
def wall_world() -> World:
    """A 10 m square with a thin wall, a disc and a sharp polygon: the geometry tests' playground."""
    return World(
        (0.0, 0.0, 10.0, 10.0),
        (8.5, 5.0),
        0.3,
        [
            Rectangle((4.9, 2.0), (5.0, 8.0)),  # 10 cm thin wall
            Circle((2.5, 7.5), 0.6),
            Polygon(((1.0, 1.0), (3.5, 1.2), (1.3, 3.4))),  # sharp corners
            Polygon(((6.5, 7.0), (8.5, 8.6), (6.2, 8.8))),
        ],
        name="walls",
    )


@pytest.fixture
def fast_config() -> Config:
    """A configuration with a short step cap, for quick episodes."""
    return Config(max_steps=3000)

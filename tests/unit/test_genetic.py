"""The genetic search's engine (lvmdo.drivers.genetic): valid, distinct, reproducible proposals, the
elite kept, and the minimum of a known function found with fewer evaluations than the space holds."""
from __future__ import annotations

import itertools
import math

import pytest

from lvmdo.drivers.genetic import GeneticSearch

CARDS = (3, 2, 4, 4, 4, 4)


def _key(g):
    # genes 2.. are per-stage choices; only the first g[0] + 2 of them are read (as an architecture's
    # materials above its number of stages are not)
    return "-".join(map(str, (g[0], g[1]) + tuple(g[2:2 + g[0] + 2])))


def _f(key):
    """A separable function with one interaction; its minimum found by enumeration below."""
    n, top, *rest = map(int, key.split("-"))
    return 10.0 * abs(n - 1) + 3.0 * top + sum((x - 2) ** 2 for x in rest) + (2.0 if top == 1 and rest[0] == 2 else 0.0)


def _run(seed, generations=8, population=8):
    ga = GeneticSearch(CARDS, _key, population, seed=seed)
    fitness, pop, gens = {}, ga.initial(), []
    for _ in range(generations):
        gens.append([_key(g) for g in pop])
        for g in pop:
            fitness.setdefault(_key(g), _f(_key(g)))
        pop = ga.next(pop, fitness)
    return ga, fitness, gens


def test_proposals_are_valid_distinct_and_reproducible():
    ga, fitness, gens = _run(seed=3)
    for gen in gens:
        assert len(set(gen)) == len(gen)  # distinct designs in every generation (the space has them)
    for key, genome in ga.genome_of.items():
        assert all(0 <= x < c for x, c in zip(genome, CARDS)) and _key(genome) == key
    assert gens == _run(seed=3)[2]  # the same seed, the same search (what --resume replays)
    assert gens != _run(seed=4)[2]


def test_the_best_so_far_stays_in_every_generation():
    ga, fitness, gens = _run(seed=1)
    for k in range(1, len(gens)):
        seen = {key for gen in gens[:k] for key in gen}
        best = min(seen, key=lambda key: (fitness[key], key))
        assert best in gens[k]  # elite = 1


def test_finds_the_minimum_with_fewer_evaluations_than_the_space():
    space = {_key(g) for g in itertools.product(*(range(c) for c in CARDS))}
    best = min(space, key=_f)
    assert _f(best) == 0.0  # 1 + 2 stages' genes at 2, top 0: "1-0-2-2-2"
    ga, fitness, gens = _run(seed=0, generations=12)
    assert min(fitness.values()) == _f(best)
    # 85 designs (8, then 7 new a generation beside the elite) of the 672 in the space; 29 of seeds 0-29 find
    # the minimum within these 12 generations (measured when this was written)
    assert len(fitness) == 85 and len(space) == 672


def test_inf_fitness_never_beats_a_design():
    ga = GeneticSearch((2, 2), lambda g: f"{g[0]}{g[1]}", 4, seed=0)
    pop = ga.initial()
    fitness = {_: math.inf for _ in ("00", "01", "10")} | {"11": 5.0}
    nxt = ga.next(pop, fitness)
    assert ga.key(nxt[0]) == "11"  # the elite


def test_bad_settings():
    with pytest.raises(ValueError, match="elite"):
        GeneticSearch((2,), str, 3, elite=3)
    with pytest.raises(ValueError, match="at least one value"):
        GeneticSearch((2, 0), str, 3)

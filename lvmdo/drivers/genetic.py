"""A generational genetic algorithm over integer genes, for the architecture search (issue 23).

Thesis Sec 6.2 recommends evolutionary optimization for the discrete choices of a vehicle (the
number of stages, their technologies). Every evaluation here is a whole coupled design, run as a
recorded DOE case (lvmdo.pipeline.architecture); so the algorithm proposes a generation, the caller
designs the generation's new architectures as one batch (the MPI ranks share it, ``--resume``
reads the recorded ones back), then asks for the next generation. OpenMDAO's SimpleGADriver
evaluates one individual at a time inside its own loop, where a generation cannot be a batch of
DOE cases, hence this small engine.

* A genome is a tuple of integers, gene ``i`` in ``range(cardinalities[i])``; ``key(genome)`` names
  the design it stands for (genes a design does not read, such as the materials of stages above
  its number of stages, give the same key). Fitness is per key, lower is better; ``inf`` for an
  architecture that could not be sized or did not converge.
* Generation 0: ``population`` random genomes of distinct keys (as far as the space has them).
* Then: the ``elite`` best keys found so far (their genomes) are kept; every other child comes from
  two parents chosen by binary tournament among the ``population`` best designs found so far (a
  (μ + λ) selection: with designs this costly, no good one is forgotten), uniform crossover with
  probability ``crossover`` (else a copy of the first parent), and a mutation of each gene with
  probability ``mutation`` to another of its values. A child whose key was already designed or is
  already in the generation is drawn again (up to ``RETRIES`` times), so that every generation
  explores new designs while the space has them.
* Deterministic: one ``numpy.random.Generator`` seeded with ``seed``, and its draws depend only on
  the fitness values (ties broken by key), so the same seed and the same fitness give the same
  search, which is what ``--resume`` relies on.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

#: draws of a child before a repeated key is accepted
RETRIES = 50


class GeneticSearch:
    """The proposals of a genetic search (module docstring)."""

    def __init__(self, cardinalities: Sequence[int], key: Callable[[tuple], str], population: int, seed: int = 0,
                 crossover: float = 0.9, mutation: float | None = None, elite: int = 1):
        if not cardinalities or min(cardinalities) < 1:
            raise ValueError(f"every gene needs at least one value, got cardinalities {list(cardinalities)}")
        if not 0 <= elite < population:
            raise ValueError(f"elite {elite} must be in [0, population {population})")
        self.cards = tuple(int(c) for c in cardinalities)
        self.key = key
        self.population = int(population)
        self.crossover = float(crossover)
        self.mutation = float(mutation) if mutation is not None else 1.0 / len(self.cards)
        self.elite = int(elite)
        self.rng = np.random.default_rng(seed)
        self.genome_of: dict[str, tuple] = {}  # every key proposed so far -> its first genome

    def _random(self) -> tuple:
        return tuple(int(self.rng.integers(c)) for c in self.cards)

    def _fresh(self, draw: Callable[[], tuple], taken: set) -> tuple:
        """``draw()`` until its key is neither designed nor taken (at most RETRIES + 1 draws)."""
        genome = draw()
        for _ in range(RETRIES):
            k = self.key(genome)
            if k not in taken and k not in self.genome_of:
                break
            genome = draw()
        return genome

    def _remember(self, genomes: list[tuple]) -> list[tuple]:
        for g in genomes:
            self.genome_of.setdefault(self.key(g), g)
        return genomes

    def initial(self) -> list[tuple]:
        out, taken = [], set()
        for _ in range(self.population):
            g = self._fresh(self._random, taken)
            taken.add(self.key(g))
            out.append(g)
        return self._remember(out)

    def _rank(self, keys, fitness: dict) -> list[str]:
        return sorted(set(keys), key=lambda k: (fitness.get(k, math.inf), k))

    def _tournament(self, pop: list[tuple], fitness: dict) -> tuple:
        a, b = (pop[int(i)] for i in self.rng.integers(len(pop), size=2))
        fa, fb = (fitness.get(self.key(g), math.inf) for g in (a, b))
        return a if (fa, self.key(a)) <= (fb, self.key(b)) else b

    def _child(self, pop: list[tuple], fitness: dict) -> tuple:
        p1, p2 = self._tournament(pop, fitness), self._tournament(pop, fitness)
        if self.rng.random() < self.crossover:
            mask = self.rng.random(len(self.cards)) < 0.5
            child = [b if m else a for a, b, m in zip(p1, p2, mask)]
        else:
            child = list(p1)
        for i, c in enumerate(self.cards):
            if c > 1 and self.rng.random() < self.mutation:
                other = int(self.rng.integers(c - 1))
                child[i] = other if other < child[i] else other + 1
        return tuple(child)

    def next(self, pop: list[tuple], fitness: dict) -> list[tuple]:
        """The next generation after ``pop`` from the fitness of every key designed."""
        ranked = self._rank(self.genome_of, fitness)
        elite = [self.genome_of[k] for k in ranked[:self.elite]]
        pop = [self.genome_of[k] for k in ranked[:self.population]]
        out, taken = list(elite), {self.key(g) for g in elite}
        while len(out) < self.population:
            g = self._fresh(lambda: self._child(pop, fitness), taken)
            taken.add(self.key(g))
            out.append(g)
        return self._remember(out)

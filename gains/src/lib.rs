//! Gain synthesis from a communication graph (graph and matrix math only, no robot code).

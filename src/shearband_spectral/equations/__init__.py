"""The one statement of the balance laws (eq. dimlessBalEqs) and everything
generated from it: linear pieces about any x-independent base state for any
k_x, and their numerical evaluation."""

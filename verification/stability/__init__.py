"""verification/stability: the stability stress tests of issue 5, part 3."""

import test_mutation


def pytest_terminal_summary(terminalreporter):
    """The number of inputs tried: one per child process, by kind of input and command."""
    tried = test_mutation.TRIED
    if not tried:
        return
    total = sum(tried.values())
    terminalreporter.write_line(
        f"mutation suite: {total} inputs tried ({len(test_mutation.MUTANTS)} mutants of the examples, seed "
        f"{test_mutation.generate.SEED}): " + ", ".join(f"{k} {v}" for k, v in sorted(tried.items())))

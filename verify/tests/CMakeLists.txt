# verify tests

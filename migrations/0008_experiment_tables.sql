-- The tabular baseline's tables an experiment counted, one row a (domain, kind): the counts are
-- evaluated natively (not as a generated program, which passes the limit on untrusted source on
-- the larger domains), so this row is the baseline's record: the table's size, its coverage of
-- the demonstrations' halves, and the time counting it took.
CREATE TABLE experiment_tables (
    experiment_id TEXT NOT NULL REFERENCES experiments(id) ON DELETE CASCADE,
    domain      TEXT NOT NULL,
    kind        TEXT NOT NULL,                  -- 'initial', 'transition', 'observation', 'reward'
    digest      TEXT NOT NULL,                  -- the four tables' name, as results.csv names them
    conditions  INTEGER NOT NULL,
    entries     INTEGER NOT NULL,               -- distinct (condition, outcome) pairs
    samples     INTEGER NOT NULL,               -- training samples counted
    bytes       INTEGER NOT NULL,               -- bytes of the conditions and outcomes kept
    train_coverage REAL,
    test_coverage  REAL,
    wall_ms     INTEGER NOT NULL,               -- counting the four tables (the same in each row)
    PRIMARY KEY (experiment_id, domain, kind)
);

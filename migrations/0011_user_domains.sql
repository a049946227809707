-- 0011: the domains users register, kept in the database as well as in the folder of the server
-- that registered them, so that every server and worker on a shared database finds them: a
-- process that lacks a user's domain writes its folder from this row (the folder is a cache of
-- it). The key is the name a user sees, so two servers cannot register one name twice.
CREATE TABLE user_domains (
    user_id     TEXT NOT NULL REFERENCES users(id) ON DELETE CASCADE,
    name        TEXT NOT NULL,
    files       TEXT NOT NULL,                  -- JSON: file name (domain.toml, api.rs, oracle.rs, expert.rs) → its text
    created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
    PRIMARY KEY (user_id, name)
);

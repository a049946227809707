-- 0004: what reading an LLM's reply changed before its code was validated (issue 14): items
-- dropped because the domain's API defines them, imports of what is in scope, tests and
-- `main`, earlier definitions of a name defined again, inherent impls on the API's types
-- rewritten into a local trait, blocks that are not code. A JSON array of
-- {action, item, line, reason} (`llm::reply::Change`); '[]' when nothing changed, and for rows
-- stored before this migration.

-- On the exchange whose reply was read.
ALTER TABLE learning_exchanges ADD COLUMN reading TEXT NOT NULL DEFAULT '[]';

-- On the node: the reading of the reply its source came from.
ALTER TABLE learning_nodes ADD COLUMN reading TEXT NOT NULL DEFAULT '[]';

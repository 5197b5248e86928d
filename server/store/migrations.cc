#include "server/store/migrations.h"

namespace conav::store {

const std::vector<Migration>& migrations() {
  // Each record is the session layer's JSON (session_record.h), with the columns a query or
  // an operator needs beside it.
  static const std::vector<Migration> steps = {
      {1,
       {"CREATE TABLE sessions ("
        " id TEXT PRIMARY KEY,"
        " owner TEXT NOT NULL,"
        " state TEXT NOT NULL,"
        " written_unix_s DOUBLE PRECISION NOT NULL,"
        " record TEXT NOT NULL)",
        "CREATE TABLE maps ("
        " id TEXT PRIMARY KEY,"
        " owner TEXT NOT NULL,"
        " record TEXT NOT NULL)"}},
      // Who serves a session's streams, until when (Unix time, s): several servers on one store.
      {2,
       {"CREATE TABLE leases ("
        " session_id TEXT PRIMARY KEY,"
        " replica TEXT NOT NULL,"
        " expires_unix_s DOUBLE PRECISION NOT NULL)"}},
      // Occupancy grids, once each by content (grid_rows.h), named by the maps and sessions
      // on them; touched_unix_s is when a record last named it.
      {3,
       {"CREATE TABLE grids ("
        " id TEXT PRIMARY KEY,"
        " cells TEXT NOT NULL,"
        " touched_unix_s DOUBLE PRECISION NOT NULL)",
        "ALTER TABLE sessions ADD COLUMN grid_id TEXT",
        "ALTER TABLE maps ADD COLUMN grid_id TEXT"}},
      // When another replica last asked for a lease (a stream of the session reached it):
      // the holder hands the session over (lease_keeper.h). NULL: nobody asked.
      {4, {"ALTER TABLE leases ADD COLUMN wanted_unix_s DOUBLE PRECISION"}},
  };
  return steps;
}

int latest_schema_version() { return migrations().back().version; }

}  // namespace conav::store

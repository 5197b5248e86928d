# One contract suite for every session store back end; PostgreSQL is started by the test.
find_package(SQLite3 REQUIRED)
conav_add_test(conav_store_test
  SOURCES store_contract_test.cc
  LIBS conav::store conav::test_support SQLite::SQLite3
  LOCK conav_postgres
  WHOLE)

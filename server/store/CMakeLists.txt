# The session store's back ends (server/session/session_store.h): SQLite and PostgreSQL.
# Only conav-server's main and the tests use it; the session layer sees the interface alone.
add_library(conav_store
  grid_rows.cc
  migrations.cc
  open_store.cc
  postgres_store.cc
  sqlite_store.cc
)
add_library(conav::store ALIAS conav_store)
target_include_directories(conav_store PUBLIC ${PROJECT_SOURCE_DIR})
find_package(SQLite3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PQXX REQUIRED IMPORTED_TARGET libpqxx)
target_link_libraries(conav_store PUBLIC conav::session
                      PRIVATE SQLite::SQLite3 PkgConfig::PQXX ZLIB::ZLIB OpenSSL::Crypto conav::warnings)

conav_add_test(conav_mock_session_test
  SOURCES mock_session_test.cc
  LIBS conav_mock_session conav::service)

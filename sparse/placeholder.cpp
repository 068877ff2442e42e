namespace ctvdb::sparse {}

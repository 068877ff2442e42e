namespace ctvdb::bench {}

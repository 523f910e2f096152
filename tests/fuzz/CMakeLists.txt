# tests/fuzz/corpus_replay_test.cpp is built by tests/CMakeLists.txt's glob; it
# replays fuzz/corpus/ through the fuzz entry points.
if(TARGET corpus_replay_test)
  target_link_libraries(corpus_replay_test PRIVATE stepsynth_fuzz_entry)
endif()

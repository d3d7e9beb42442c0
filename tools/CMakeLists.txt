add_subdirectory(topic)

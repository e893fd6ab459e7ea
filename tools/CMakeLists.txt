add_subdirectory(derive-profiles)

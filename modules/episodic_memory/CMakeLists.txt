# Transient episodic memory and declarative memory: sparse distributed memories (modules/sdm)
# of the broadcasts' node labels, cued by the workspace (docs/modules/episodic_memory.md).
lida_add_module(episodic_memory
  SOURCES src/episodic_memory.cpp
  LIBS lida_sdm
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include)

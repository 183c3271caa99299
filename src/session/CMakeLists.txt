# The lab session: the one way a command opens a lab (its lock, its instruments, the guardian that
# watches coils a dead command would leave energised). It alone links the lab assembly, and
# PRIVATE, so that the commands linking it cannot see hardware/assembly.
helmcal_module(helmcal_session ${CMAKE_CURRENT_SOURCE_DIR})
helmcal_link(helmcal_session helmcal_common helmcal_hardware helmcal_sim helmcal_sequencer spdlog::spdlog fmt::fmt)
target_link_libraries(helmcal_session PRIVATE helmcal_lab_assembly)

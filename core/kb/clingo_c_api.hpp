// The part of clingo's C API (version 5.4, Debian's `gringo` package) that aspomdp uses.
//
// Debian ships libclingo.so.3 without clingo.h, so the declarations are written here from
// clingo's public v5.4.1 API documentation. C symbols carry no types: a wrong parameter list
// would link and then misbehave, so every function declared here is exercised by
// tests/test_asp.cpp. Only core/kb/asp.cpp includes this file.
#pragma once

#include <cstddef>
#include <cstdint>

extern "C" {

using clingo_literal_t = int32_t;
using clingo_id_t = uint32_t;
using clingo_symbol_t = uint64_t;
using clingo_symbolic_atom_iterator_t = uint64_t;
using clingo_error_t = int;
using clingo_warning_t = int;
using clingo_truth_value_t = int;
using clingo_symbol_type_t = int;
using clingo_show_type_bitset_t = unsigned;
using clingo_solve_mode_bitset_t = unsigned;
using clingo_solve_result_bitset_t = unsigned;
using clingo_solve_event_type_t = unsigned;

struct clingo_control;
struct clingo_solve_handle;
struct clingo_model;
struct clingo_symbolic_atoms;
using clingo_control_t = clingo_control;
using clingo_solve_handle_t = clingo_solve_handle;
using clingo_model_t = clingo_model;
using clingo_symbolic_atoms_t = clingo_symbolic_atoms;

struct clingo_part_t {
  const char* name;
  const clingo_symbol_t* params;
  size_t size;
};

using clingo_logger_t = void (*)(clingo_warning_t code, const char* message, void* data);
using clingo_ground_callback_t = bool (*)(const void* location, const char* name,
                                          const clingo_symbol_t* arguments, size_t arguments_size,
                                          void* data, void* symbol_callback,
                                          void* symbol_callback_data);
using clingo_solve_event_callback_t = bool (*)(clingo_solve_event_type_t type, void* event,
                                               void* data, bool* goon);

enum : int {
  clingo_error_success = 0,
  clingo_error_runtime = 1,
  clingo_error_logic = 2,
  clingo_error_bad_alloc = 3,
  clingo_error_unknown = 4
};
enum : int {
  clingo_truth_value_free = 0,
  clingo_truth_value_true = 1,
  clingo_truth_value_false = 2
};
enum : int {
  clingo_symbol_type_infimum = 0,
  clingo_symbol_type_number = 1,
  clingo_symbol_type_string = 4,
  clingo_symbol_type_function = 5,
  clingo_symbol_type_supremum = 7
};
enum : unsigned { clingo_show_type_shown = 2, clingo_show_type_atoms = 4 };
enum : unsigned { clingo_solve_mode_yield = 2 };
enum : unsigned {
  clingo_solve_result_satisfiable = 1,
  clingo_solve_result_unsatisfiable = 2,
  clingo_solve_result_exhausted = 4,
  clingo_solve_result_interrupted = 8
};

// Only the statement's location is read: what clingo_parse_program reports is used to learn
// which files clingo's own parser reads (asp::files_clingo_reads).
struct clingo_location_t {
  const char* begin_file;
  const char* end_file;
  size_t begin_line;
  size_t end_line;
  size_t begin_column;
  size_t end_column;
};
struct clingo_ast_statement_t {
  clingo_location_t location;
  int type;
  const void* data;
};
using clingo_ast_callback_t = bool (*)(const clingo_ast_statement_t* statement, void* data);

void clingo_version(int* major, int* minor, int* revision);
clingo_error_t clingo_error_code();
const char* clingo_error_message();

bool clingo_control_new(const char* const* arguments, size_t arguments_size, clingo_logger_t logger,
                        void* logger_data, unsigned message_limit, clingo_control_t** control);
void clingo_control_free(clingo_control_t* control);
bool clingo_control_load(clingo_control_t* control, const char* file);
bool clingo_control_add(clingo_control_t* control, const char* name, const char* const* parameters,
                        size_t parameters_size, const char* program);
bool clingo_control_ground(clingo_control_t* control, const clingo_part_t* parts, size_t parts_size,
                           clingo_ground_callback_t ground_callback, void* ground_callback_data);
bool clingo_control_solve(clingo_control_t* control, clingo_solve_mode_bitset_t mode,
                          const clingo_literal_t* assumptions, size_t assumptions_size,
                          clingo_solve_event_callback_t notify, void* data,
                          clingo_solve_handle_t** handle);
bool clingo_control_symbolic_atoms(const clingo_control_t* control,
                                   const clingo_symbolic_atoms_t** atoms);
void clingo_control_interrupt(clingo_control_t* control);
bool clingo_control_assign_external(clingo_control_t* control, clingo_literal_t literal,
                                    clingo_truth_value_t value);

bool clingo_parse_program(const char* program, clingo_ast_callback_t callback, void* callback_data,
                          clingo_logger_t logger, void* logger_data, unsigned message_limit);

bool clingo_symbolic_atoms_find(const clingo_symbolic_atoms_t* atoms, clingo_symbol_t symbol,
                                clingo_symbolic_atom_iterator_t* iterator);
bool clingo_symbolic_atoms_is_valid(const clingo_symbolic_atoms_t* atoms,
                                    clingo_symbolic_atom_iterator_t iterator, bool* valid);
bool clingo_symbolic_atoms_literal(const clingo_symbolic_atoms_t* atoms,
                                   clingo_symbolic_atom_iterator_t iterator,
                                   clingo_literal_t* literal);

bool clingo_solve_handle_get(clingo_solve_handle_t* handle, clingo_solve_result_bitset_t* result);
bool clingo_solve_handle_model(clingo_solve_handle_t* handle, const clingo_model_t** model);
bool clingo_solve_handle_resume(clingo_solve_handle_t* handle);
bool clingo_solve_handle_close(clingo_solve_handle_t* handle);

bool clingo_model_symbols_size(const clingo_model_t* model, clingo_show_type_bitset_t show,
                               size_t* size);
bool clingo_model_symbols(const clingo_model_t* model, clingo_show_type_bitset_t show,
                          clingo_symbol_t* symbols, size_t size);

clingo_symbol_type_t clingo_symbol_type(clingo_symbol_t symbol);
bool clingo_symbol_name(clingo_symbol_t symbol, const char** name);
bool clingo_symbol_arguments(clingo_symbol_t symbol, const clingo_symbol_t** arguments,
                             size_t* arguments_size);
bool clingo_symbol_number(clingo_symbol_t symbol, int* number);
bool clingo_symbol_string(clingo_symbol_t symbol, const char** string);
bool clingo_symbol_is_negative(clingo_symbol_t symbol, bool* negative);
bool clingo_symbol_to_string_size(clingo_symbol_t symbol, size_t* size);
bool clingo_symbol_to_string(clingo_symbol_t symbol, char* string, size_t size);
bool clingo_symbol_is_equal_to(clingo_symbol_t a, clingo_symbol_t b);
bool clingo_symbol_is_less_than(clingo_symbol_t a, clingo_symbol_t b);
void clingo_symbol_create_number(int number, clingo_symbol_t* symbol);
bool clingo_symbol_create_id(const char* name, bool positive, clingo_symbol_t* symbol);
bool clingo_symbol_create_function(const char* name, const clingo_symbol_t* arguments,
                                   size_t arguments_size, bool positive, clingo_symbol_t* symbol);
}

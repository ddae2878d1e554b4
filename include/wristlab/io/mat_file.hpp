#pragma once
/// \file io/mat_file.hpp
/// MATLAB .mat files (v5, v7 compressed and v7.3/HDF5, read with matio) as tables. A file holds
/// a table as
///   - variables named as the CSV's columns (`time`, `alpha`, `beta`, `gamma`, `alpha_dot`, ...),
///     each a real numeric vector (n x 1 or 1 x n) of one length n;
///   - one 1 x 1 struct whose fields are those vectors (`rec.time`, `rec.alpha`, ...): the fields
///     are the columns, under their own names;
///   - a real n x k matrix `data`, whose columns are named `data(:,1)` ... `data(:,k)` for a
///     column mapping (io/column_mapping.hpp: `columns = { time = "data(:,1)", ... }`);
/// or any mix of these with the same n. Scalars and text (char arrays: a subject's name, a
/// sample rate) are left out. Values are read in double precision (single and integer classes
/// converted exactly) and held as format_double() text, so a value reads back bit for bit; the
/// row's "line" in messages is its element number (1-based).

#include <string>

#include "wristlab/io/csv.hpp"

namespace wristlab {

/// Reads a .mat file as a table (columns in the order of the file's variables). Refused with an
/// InputError naming the file and the variable (`rec.alpha` for a field): a file matio cannot
/// open, no vector or matrix at all, a complex, sparse, logical, cell or nested-struct variable,
/// more than two dimensions, a struct array, a length that differs from the first vector's, a
/// non-finite element (with its index), and a name that repeats a column.
CsvTable read_mat_file(const std::string& path);

/// Writes a table as a .mat file (v5, compressed): one n x 1 double vector per column, named as
/// the column. Refused, naming `path` and the column, before anything is written: a column name
/// that is not a MATLAB variable name (a letter, then letters, digits, '_'; at most 63) or a
/// cell that is not a finite number. Written to a temporary file and renamed over `path`.
void write_mat_file(const std::string& path, const CsvTable& table);

/// Writes a summary table (a study's predictions) as a .mat file (v5, compressed): a column whose
/// cells are all numbers or "nan" as an n x 1 double vector (NaN where "nan"), any other as an
/// n x 1 cell array of char row vectors (MATLAB's cellstr). Refused, before anything is written,
/// for a column name that is not a MATLAB variable name or a row of another width.
void write_mat_summary_table(const std::string& path, const CsvTable& table);

}  // namespace wristlab

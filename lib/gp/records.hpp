// Reading a stream of records checked against the problem and config that
// will use them (every mismatch refused at the record's line:col), and
// writing one.
#pragma once
#include <string>
#include <vector>

#include "gp/config.hpp"
#include "gp/individual.hpp"
#include "gp/problem.hpp"

namespace gp {

// Checks each record against the problem and config: its controllers are
// exactly the ones the problem drives (none missing, none unknown), its
// (group N) is one of the configured groups, and with unique_ids no id is
// given twice.  Throws InputError at the record's line:col.
void check_records(const std::vector<Individual>& pop, const Problem& p, const Config& cfg, const std::string& source,
                   bool unique_ids);

// read_population with the config's nodeLimit, then check_records;
// keep_ctl_text as for parse_population.
std::vector<Individual> read_records(const std::string& path, const Problem& p, const Config& cfg, bool unique_ids,
                                     int keep_ctl_text = 0);

// Writes every record to standard output, one a line, in writes of about
// a megabyte (a large population is never held twice, once as text).
void write_records(const std::vector<Individual>& pop, const Problem& p);
void write_records(const std::vector<const Individual*>& pop, const Problem& p);

}  // namespace gp

#pragma once
/// @file Umbrella header of hyfcq_introspection: IDL schema registry, schema-driven CDR codec
/// and YAML rendering. Pure library (no Fast DDS headers); works on byte vectors.
#include "hyfcq/introspection/cdr_codec.hpp"
#include "hyfcq/introspection/type_registry.hpp"
#include "hyfcq/introspection/value.hpp"
#include "hyfcq/introspection/yaml_format.hpp"

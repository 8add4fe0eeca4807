// The binding tables of the engine's options (engine/config/binding.hpp): every numeric field
// of SystemOptions and of the laws' Params it holds, with its config key, dimension, rule and
// doc. The schema (engine_schema.cpp), system_from_config and SystemOptions::validate all read
// these tables, so each default (the structs' initializers) and each rule is written once.
#pragma once

#include "engine/config/binding.hpp"
#include "engine/system/system.hpp"

namespace aggfit {

const BindingTable<SystemOptions>& system_binding();            // time, damping, neighbor, walls
const BindingTable<InteractionOptions>& interaction_binding();  // material.restitution, ...
const BindingTable<SolidBond::Params>& bond_binding();          // bond.*, MODEL.md §3
const BindingTable<VanDerWaals>& vdw_binding();                 // vdw.*, MODEL.md §4

}  // namespace aggfit

#pragma once
// A vbi case split over a link (docs/LINK.md), its two halves as runs of the
// run API, each writing its own run directory: the table side (`vrths
// serve`: the case's plant, sensors, table controller and interlocks, the
// reference from a TableLink instead of the bridge) and the substructure
// side (`vrths vbi --link`: the case's bridge substructure, one reference
// channel per table, driven by the table's measurements). What each side
// writes, and that joined they hold the in-process run's: docs/LINK.md.

#include "Run.h"
#include "apps/link/OpenFresco.h"
#include "apps/link/SubstructureLink.h"
#include "apps/link/TableLink.h"

namespace vrths {

/// What the table of a vbi case offers a substructure (TableLink::Offer):
/// its rate and samples, its specimen and tables, the names of its own
/// columns. ConfigError for a case that has no table controller. Called
/// before the table's socket is bound.
TableLink::Offer tableOfferOf(const Case& c);

/// The table side's copy of the case's bridge substructure, asked for
/// nothing but the known part of the references (TableLink::setPreview):
/// made before the handshake, since laying a rough track takes a while and
/// the substructure's watchdog runs from the handshake to sample 0.
std::unique_ptr<ReferenceSource> tablePreviewOf(const Case& c);

/// The table side of a vbi case over an accepted link: runs the case with
/// the link as its substructure (the link's preview made here when it has
/// none), then tells the peer how it ended (BYE).
RunResult runTableSide(const Case& c, TableLink& link, const RunOutput& out = {},
                       const ProgressCallback& progress = {});

/// ConfigError when a case cannot be a link's substructure side (not an RTHS
/// vbi case, --compare-standard, realtime = on): the checks of
/// runSubstructureSide, for a caller to make before it opens the link's socket.
void checkSubstructureCase(const Case& c);

/// The substructure side of a vbi case: the handshake (ConfigError when the
/// table runs another specimen or number of tables, std::runtime_error when
/// it refuses otherwise or does not answer; nothing is written then),
/// then one bridge step per measurement received. Status ok when every
/// sample was answered; interlock on the watchdog (link.timeout), when the
/// table stopped early (link.peer_stopped), sent a value not finite or out
/// of range (link.bad_measurement, LinkSession.h badMeasurementOf) or the
/// substructure failed (reference.error); interrupted on SIGINT/SIGTERM (the table is told).
RunResult runSubstructureSide(const Case& c, SubstructureLink& link, const RunOutput& out = {},
                              const ProgressCallback& progress = {});

/// What the OpenFresco server answers with for a chirp case's tables: the
/// quarter vehicle's masses (none with specimen = off) and the oil-column
/// stiffness of the identified Eq. 5 table, k_h = -model.a32 * m_t
/// (model.platen_mass, 0: table.platen_mass); for the car each table's
/// platen mass and k_h (the client's n = the tables degrees of freedom).
OpenFrescoServer::Specimen openFrescoSpecimenOf(const Case& c);

/// The table of a chirp case driven by an accepted OpenFresco client
/// (`vrths serve --protocol openfresco`): its reference is the client's
/// trials, metrics.json names it "openfresco" and adds the server's
/// "openfresco" object. The run ends when the client sends DIE (status ok),
/// at the case's last sample, or by the server's watchdog (exit 3).
RunResult runOpenFrescoServer(const Case& c, OpenFrescoServer& server, const RunOutput& out = {},
                              const ProgressCallback& progress = {});

}  // namespace vrths

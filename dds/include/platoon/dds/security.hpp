#pragma once
// DDS Security (authentication, access control, encryption) for one process:
// the Cyclone <Security> configuration of one identity of a PKI made by
// scripts/make-pki.sh, every file checked before Cyclone sees it (Cyclone's
// own errors do not name the file), and the participant GUID binding that
// tells a reader which identity wrote a sample.
#include <dds/dds.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

namespace platoon::dds {

// One identity of a PKI directory: "emulator", "agent-3", "gateway", ...
struct SecureIdentity {
  std::filesystem::path pki_dir;
  std::string name;
};

// The files of an identity (the layout of scripts/make-pki.sh).
struct IdentityFiles {
  std::filesystem::path identity_ca, permissions_ca, governance;  // shared
  std::filesystem::path certificate, private_key, permissions;    // the identity's own
};
IdentityFiles identity_files(const SecureIdentity& identity);

// Checks that every file of `identity` is there and is what Cyclone needs:
// the certificate is signed by the identity CA, the private key is the
// certificate's, governance and permissions are S/MIME documents signed by
// the permissions CA. Throws core::ConfigError(file, what, problem).
void check_identity(const SecureIdentity& identity);

// `base_xml` (the loopback configuration or a --dds-config file) followed by
// the <Security> element of `identity`, as one Cyclone configuration string
// (Cyclone merges the fragments in order). Checks the identity first.
std::string secure_config_xml(const std::string& base_xml, const SecureIdentity& identity);

// The first 6 bytes of the GUID prefix of every participant authenticated
// with the certificate in `certificate_file`: DDS Security 1.1 §9.3.3 derives
// them (a flag bit and 47 bits of the SHA-256 of the certificate's subject
// name), and the authentication handshake refuses a peer whose participant
// data does not carry the prefix of the certificate it presents. Throws
// core::ConfigError when the file is not a certificate.
using IdentityPrefix = std::array<std::uint8_t, 6>;
IdentityPrefix identity_prefix(const std::filesystem::path& certificate_file);
bool has_identity(const dds_guid_t& participant, const IdentityPrefix& prefix);

}  // namespace platoon::dds

<?xml version="1.0" encoding="UTF-8"?>
<!-- DDS Security fragment (Cyclone DDS's builtin plugins: PKI-DH authentication,
     access control by signed governance and permissions, AES-GCM encryption).
     It sets security only: list it after the loopback or the LAN profile, which
     Cyclone merges with it:
       CYCLONEDDS_URI=file:///etc/mrmp/cyclonedds-lan.xml,file:///etc/mrmp/cyclonedds-secure.xml
     The material comes from deploy/security/make-identities.sh OUTDIR:
       MRMP_SECURITY_DIR       that OUTDIR, or a copy holding identity_ca.pem,
                               permissions_ca.pem, governance.p7s and
                               identities/<identity>/ (required)
       MRMP_SECURITY_IDENTITY  the identity this process runs as: mrmpd, operator,
                               robot, or a name given to --robot / --operator (required)
       MRMP_SECURITY_LIBDIR    where libdds_security_{auth,ac,crypto}.so are (default:
                               Debian's /usr/lib/x86_64-linux-gnu/libddsc0debian)
     Without the two required variables no participant can be created (Cyclone
     reports which one is missing). deploy/security/README.md has the whole setup. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <Security>
      <Authentication>
        <Library path="${MRMP_SECURITY_LIBDIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_auth.so"
                 initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${MRMP_SECURITY_DIR:?is not set (the make-identities.sh output directory)}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${MRMP_SECURITY_DIR}/identities/${MRMP_SECURITY_IDENTITY:?is not set (mrmpd, operator, robot, ...)}/cert.pem</IdentityCertificate>
        <PrivateKey>file:${MRMP_SECURITY_DIR}/identities/${MRMP_SECURITY_IDENTITY}/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="${MRMP_SECURITY_LIBDIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_ac.so"
                 initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${MRMP_SECURITY_DIR}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${MRMP_SECURITY_DIR}/governance.p7s</Governance>
        <Permissions>file:${MRMP_SECURITY_DIR}/identities/${MRMP_SECURITY_IDENTITY}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="${MRMP_SECURITY_LIBDIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_crypto.so"
                 initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>

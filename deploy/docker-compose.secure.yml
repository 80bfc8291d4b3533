# Secure mode (DDS-Security: PKI-DH authentication, access control, AES-GCM-GMAC encryption)
# of the compose deployment, as an override of docker-compose.yml:
#
#   deploy/security/make_pki.sh --out /srv/nadc-pki --compose     # the PKI, outside git
#   export NADC_PKI=/srv/nadc-pki
#   docker-compose -f deploy/docker-compose.yml -f deploy/docker-compose.secure.yml up -d
#
# Every container gets, read-only under /etc/nadc/pki, the two CA certificates, the signed
# governance and its own identity directory (certificate, key, signed permissions) — never
# another identity's key, never the CA keys (ca-private/). Its secure profile (compose.xml plus
# the security properties of its identity, written by make_pki.sh) is mounted where
# docker-compose.yml mounts compose.xml, so the services' commands stay as they are and every
# participant is still created from the profile. cli and recorder share the client identity
# (least privilege: read every topic, publish only Disturbance and PlanRequest).
# NADC_PKI: the directory make_pki.sh wrote (absolute, or relative to deploy/). See
# deploy/README.md, "Secure mode".

x-trust:  # what every identity needs to check its peers
  - &identity_ca ${NADC_PKI:?set NADC_PKI to the directory of deploy/security/make_pki.sh --compose}/identity_ca.pem:/etc/nadc/pki/identity_ca.pem:ro
  - &permissions_ca ${NADC_PKI:?}/permissions_ca.pem:/etc/nadc/pki/permissions_ca.pem:ro
  - &governance ${NADC_PKI:?}/governance.p7s:/etc/nadc/pki/governance.p7s:ro

services:
  plant:
    volumes:
      - *identity_ca
      - *permissions_ca
      - *governance
      - ${NADC_PKI:?}/plant:/etc/nadc/pki/plant:ro
      - ${NADC_PKI:?}/profiles/secure-plant.xml:/etc/nadc/profiles/compose.xml:ro

  controller:
    volumes:
      - *identity_ca
      - *permissions_ca
      - *governance
      - ${NADC_PKI:?}/controller:/etc/nadc/pki/controller:ro
      - ${NADC_PKI:?}/profiles/secure-controller.xml:/etc/nadc/profiles/compose.xml:ro

  planner:
    volumes:
      - *identity_ca
      - *permissions_ca
      - *governance
      - ${NADC_PKI:?}/planner:/etc/nadc/pki/planner:ro
      - ${NADC_PKI:?}/profiles/secure-planner.xml:/etc/nadc/profiles/compose.xml:ro

  monitor:
    volumes:
      - *identity_ca
      - *permissions_ca
      - *governance
      - ${NADC_PKI:?}/monitor:/etc/nadc/pki/monitor:ro
      - ${NADC_PKI:?}/profiles/secure-monitor.xml:/etc/nadc/profiles/compose.xml:ro

  recorder:
    volumes:
      - *identity_ca
      - *permissions_ca
      - *governance
      - ${NADC_PKI:?}/client:/etc/nadc/pki/client:ro
      - ${NADC_PKI:?}/profiles/secure-client.xml:/etc/nadc/profiles/compose.xml:ro

  cli:
    volumes:
      - *identity_ca
      - *permissions_ca
      - *governance
      - ${NADC_PKI:?}/client:/etc/nadc/pki/client:ro
      - ${NADC_PKI:?}/profiles/secure-client.xml:/etc/nadc/profiles/compose.xml:ro

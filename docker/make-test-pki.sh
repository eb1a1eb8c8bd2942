#!/usr/bin/env bash
# docker/make-test-pki.sh DIR: a test PKI for the secure profile (Cyclone DDS Security,
# README "Security"). Makes, with openssl:
#
#   DIR/ca/identity_ca.pem, DIR/ca/identity_ca_key.pem
#                                      the identity CA: issues the role certificates and
#                                      signs nothing else
#   DIR/ca/permissions_ca.pem, DIR/ca/permissions_ca_key.pem
#                                      the permissions CA: signs the governance and the
#                                      permissions documents and issues no certificate
#                                      (so no role key chains to it: a document a role
#                                      signs with its own key is not trusted anywhere).
#                                      Both keys stay here, never copied to a machine.
#   DIR/governance.xml                 the domain rules, unsigned (for reading)
#   DIR/<role>/                        one self-contained folder per role: coordinator,
#                                      worker, client
#       identity_ca.pem permissions_ca.pem   the two CA certificates (trust anchors)
#       cert.pem key.pem                     the role's identity certificate and key
#       governance.p7s                       governance.xml signed by the permissions CA
#       permissions.xml permissions.p7s      the role's grant, and signed by the
#                                            permissions CA (S/MIME)
#
# A program started with `--secure DIR` uses DIR/<its role> (ragmop-coordinator:
# coordinator, ragmop-worker: worker, ragmop: client); `--secure DIR/<role>` names a role
# folder directly (what a machine gets copied). Governance: no unauthenticated
# participant joins (allow_unauthenticated_participants false, join access control on);
# discovery, liveliness and every ragmop_* topic (cases, jobs, results, progress, status)
# encrypted and authenticated (AES-GCM). Permissions:
#   coordinator  publishes and subscribes every ragmop_* topic;
#   worker       publishes only its answers (ragmop_ResultBatch, and the single-message
#                ragmop_JobResult, ragmop_SampleResult) and ragmop_WorkerStatus, reads
#                the jobs (ragmop_JobBatch, ragmop_Job) and case definitions sent to it
#                (so it cannot publish case results, case status, progress or jobs);
#   client       publishes only requests (ragmop_*Request), reads replies, status,
#                progress and case/study results (so it cannot publish jobs or results,
#                nor read jobs and job results).
# Certificates are valid for 10 years from now. Test PKI: keys are unencrypted.
set -euo pipefail
set -f   # no globbing: the topic patterns (ragmop_*) are for Cyclone, not for the shell

if [ $# -ne 1 ] || [ -z "$1" ]; then
  echo "usage: $0 DIR   (makes a test CA, coordinator/worker/client certificates and signed" >&2
  echo "                 governance and permissions documents in DIR)" >&2
  exit 2
fi
command -v openssl >/dev/null || { echo "make-test-pki: openssl not found; run docker/install-deps.sh" >&2; exit 2; }

DIR=$1
mkdir -p "$DIR/ca"
DIR=$(cd "$DIR" && pwd)
ORG="RAGMOP test PKI"
DAYS=3650
NOT_BEFORE=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)
NOT_AFTER=$(date -u -d "+$DAYS days" +%Y-%m-%dT%H:%M:%S)
export OPENSSL_CONF=/dev/null   # no site configuration changes what is made

key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1" 2>/dev/null; chmod 600 "$1"; }

# ca NAME CN KEYUSAGE: a self-signed CA, EC P-256 (Cyclone's PKI-DH plugin takes RSA-2048
# or P-256), as DIR/ca/NAME.pem and DIR/ca/NAME_key.pem.
ca() {
  key "$DIR/ca/$1_key.pem"
  openssl req -new -x509 -sha256 -days "$DAYS" -key "$DIR/ca/$1_key.pem" -out "$DIR/ca/$1.pem" \
    -subj "/O=$ORG/CN=$2" -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,$3"
}
# The identity CA signs certificates only. The permissions CA signs documents only
# (digitalSignature, the S/MIME purpose; no keyCertSign, so nothing chains to it).
ca identity_ca "RAGMOP test identity CA" "keyCertSign,cRLSign"
ca permissions_ca "RAGMOP test permissions CA" "digitalSignature"

# Domain ids 0..230: every id RAGMOP_DDS_DOMAIN accepts.
cat > "$DIR/governance.xml" <<'EOF'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
EOF

topics() { for t in "$@"; do printf '<topic>%s</topic>' "$t"; done; }

# grant ROLE PUBLISH-TOPICS SUBSCRIBE-TOPICS (space-separated fnmatch patterns). Every
# partition: jobs travel in ragmop.worker.<id>, the rest in the default partition.
grant() {
  local role=$1 pub=$2 sub=$3
  cat <<EOF
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="ragmop_$role">
      <subject_name>CN=ragmop $role,O=$ORG</subject_name>
      <validity><not_before>$NOT_BEFORE</not_before><not_after>$NOT_AFTER</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish><topics>$(topics $pub)</topics><partitions><partition>*</partition></partitions></publish>
        <subscribe><topics>$(topics $sub)</topics><partitions><partition>*</partition></partitions></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
EOF
}

role() {
  local role=$1 pub=$2 sub=$3 d="$DIR/$1"
  mkdir -p "$d"
  key "$d/key.pem"
  openssl req -new -sha256 -key "$d/key.pem" -subj "/O=$ORG/CN=ragmop $role" -out "$d/cert.csr"
  openssl x509 -req -sha256 -days "$DAYS" -in "$d/cert.csr" -CA "$DIR/ca/identity_ca.pem" -CAkey "$DIR/ca/identity_ca_key.pem" \
    -set_serial "0x$(openssl rand -hex 8)" -out "$d/cert.pem" \
    -extfile <(printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n') 2>/dev/null
  rm -f "$d/cert.csr"
  cp "$DIR/ca/identity_ca.pem" "$d/identity_ca.pem"
  cp "$DIR/ca/permissions_ca.pem" "$d/permissions_ca.pem"
  grant "$role" "$pub" "$sub" > "$d/permissions.xml"
  openssl smime -sign -text -in "$d/permissions.xml" -out "$d/permissions.p7s" \
    -signer "$DIR/ca/permissions_ca.pem" -inkey "$DIR/ca/permissions_ca_key.pem"
  openssl smime -sign -text -in "$DIR/governance.xml" -out "$d/governance.p7s" \
    -signer "$DIR/ca/permissions_ca.pem" -inkey "$DIR/ca/permissions_ca_key.pem"
}

role coordinator "ragmop_*" "ragmop_*"
role worker "ragmop_ResultBatch ragmop_JobResult ragmop_SampleResult ragmop_WorkerStatus" "ragmop_JobBatch ragmop_Job ragmop_CaseDefinition"
role client "ragmop_*Request" \
  "ragmop_CaseReply ragmop_ControlReply ragmop_CaseStatus ragmop_CaseResult ragmop_Progress ragmop_StudyStatus ragmop_StudyResult ragmop_WorkerStatus"

echo "make-test-pki: test identity and permissions CAs and coordinator, worker, client identities in $DIR" \
     "(start each program with --secure $DIR, or copy $DIR/<role> to a machine and pass --secure that folder)"

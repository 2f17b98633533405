# One classical message of the BB84 exchange on the directed link source_der > destination_der
# (sifting, error estimation, error correction, verification, privacy amplification, abort, and the
# receiver's "hello" that asks the sender to start). It travels in the clear (an eavesdropper reads it)
# and is authenticated: the tag is HMAC-SHA256, under the link's pre-shared authentication key, of the
# message's canonical bytes (qsdc_ros/security/bb84_messages.py: ClassicalMessage.signed_bytes).
uint16 source_der               # the exchange's link: its sender DER (BB84 "alice"), 1-based
uint16 destination_der          # the exchange's link: its receiver DER ("bob"), 1-based
string sender                   # "alice" or "bob": the end of the link that wrote this message
uint32 seq                      # per-sender sequence number from 0 (a "hello" is outside the sequence: 0)
string kind                     # bases, sift, estimate, parities, query, answer, pass_done, verify, verified, amplify, abort, hello
string payload                  # JSON object; bit strings as hex of numpy.packbits
uint8[] auth_tag                # HMAC-SHA256 tag (32 bytes)
